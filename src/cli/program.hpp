#pragma once
// huecap is several programs behind one command (README, "Layout"): the front, bin/huecap
// (front_main.cpp), runs the light subcommands itself; each other subcommand lives in the
// program that links the heavy libraries it needs (libexec/huecap/huecap-*, program_main.cpp),
// and the front hands the whole command line to it. cmake/HuecapPrograms.cmake says which
// program carries which subcommands and generates the tables declared here.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace huecap::cli {

using AddCommand = void (*)(CLI::App&);

struct CarriedCommand {
    const char* name;
    AddCommand add;
};

struct ProgramCommand {
    const char* name;
    const char* description;
    const char* program;  // the huecap program that carries it ("huecap-vision")
};

// Generated for each program: its file name and the subcommands it runs itself, in help order.
extern const char* const kProgramName;
extern const std::vector<CarriedCommand> kCarriedCommands;
// Generated for the front only: every subcommand of every other program, in help order, as that
// program describes it (each writes its part with --write-command-table at build time).
extern const std::vector<ProgramCommand> kProgramCommands;

// What every huecap program shows at the top of --help, and --version.
void describe_huecap(CLI::App& app);

// Parses and runs; "huecap: error: ..." and exit 1 for an Error, CLI11's usage message and exit
// code for a bad command line. A ProgramHandoff is passed on to the caller.
int run_app(CLI::App& app, int argc, char** argv);

// Replaces this process with the named huecap program, same arguments. Returns only on failure
// (the program is missing or cannot run), with an error printed and 1 to exit with; `why` says
// what needed the program.
int hand_over(const std::string& program, char** argv, const std::string& why);

}  // namespace huecap::cli
