// main() of the huecap programs behind the front (libexec/huecap/huecap-*): the same command
// line interface, carrying only the subcommands generated into kCarriedCommands.
#include <fstream>
#include <iostream>
#include <string>

#include "program.hpp"

namespace {

// The build writes each program's part of the front's subcommand table with this (hidden)
// option, so the front lists every subcommand as its program describes it.
int write_command_table(CLI::App& app, const char* path) {
    std::ofstream out(path);
    for (const CLI::App* cmd : app.get_subcommands([](const CLI::App*) { return true; }))
        out << "{\"" << cmd->get_name() << "\", R\"huecap(" << cmd->get_description() << ")huecap\", \""
            << huecap::cli::kProgramName << "\"},\n";
    out.close();
    if (!out) {
        std::cerr << "huecap: error: cannot write " << path << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"", "huecap"};
    huecap::cli::describe_huecap(app);
    for (const auto& command : huecap::cli::kCarriedCommands) command.add(app);
    if (argc == 3 && std::string(argv[1]) == "--write-command-table") return write_command_table(app, argv[2]);
    return huecap::cli::run_app(app, argc, argv);
}
