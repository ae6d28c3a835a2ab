// main() of the huecap front (bin/huecap): --help, --version and the light subcommands (info,
// convert, solve on huecap's own formats) run here without loading OpenCV, OSMesa, assimp or
// ffmpeg; every other command line goes whole to the program that carries it (program.hpp), and
// so does one of info, convert or solve that names a file only assimp reads, at the first
// question about that file (src/import/assimp_handoff.cpp).
#include <CLI/CLI.hpp>

#include <cstring>
#include <set>
#include <string>

#include "huecap/program_handoff.hpp"
#include "program.hpp"

namespace {

using namespace huecap::cli;

const CarriedCommand* carried(const char* name) {
    for (const auto& c : kCarriedCommands)
        if (std::strcmp(c.name, name) == 0) return &c;
    return nullptr;
}

const ProgramCommand* elsewhere(const char* name) {
    for (const auto& c : kProgramCommands)
        if (std::strcmp(c.name, name) == 0) return &c;
    return nullptr;
}

// A subcommand the front lists but another program runs: it takes everything after its name as
// it is, help included, and the program parses it.
void add_handed_over_command(CLI::App& app, const ProgramCommand& c) {
    CLI::App* cmd = app.add_subcommand(c.name, c.description);
    cmd->set_help_flag();
    cmd->prefix_command();
    cmd->allow_extras();
    cmd->callback([c] { throw huecap::ProgramHandoff(c.program, std::string("`huecap ") + c.name + "`"); });
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc >= 2 && !carried(argv[1])) {
            if (const ProgramCommand* c = elsewhere(argv[1]))
                return hand_over(c->program, argv, std::string("`huecap ") + c->name + "`");
        }
        CLI::App app{"", "huecap"};
        describe_huecap(app);
        std::set<std::string> added;  // in help order; a subcommand two programs carry is listed once
        for (const ProgramCommand& c : kProgramCommands) {
            if (!added.insert(c.name).second) continue;
            if (const CarriedCommand* here = carried(c.name)) here->add(app);
            else add_handed_over_command(app, c);
        }
        for (const CarriedCommand& c : kCarriedCommands)
            if (added.insert(c.name).second) c.add(app);
        return run_app(app, argc, argv);
    } catch (const huecap::ProgramHandoff& h) {
        return hand_over(h.program(), argv, h.what());
    }
}
