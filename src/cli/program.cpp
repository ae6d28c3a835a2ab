#include "program.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <unistd.h>

#include "huecap/install_layout.hpp"
#include "huecap/program_handoff.hpp"

namespace huecap::cli {

void describe_huecap(CLI::App& app) {
    app.description(
        "huecap: colour-marker stereo motion capture to BVH and glTF.\n"
        "Finds coloured markers in two camera views, triangulates and tracks them, solves a\n"
        "skeleton and writes BVH (Blender) and glTF/GLB (game engines). Marker files from\n"
        "Vicon, Qualisys, OptiTrack and OpenSim (C3D, TRC, CSV) enter at the solver.");
    app.set_version_flag("--version", "huecap 0.1.0");
    app.require_subcommand(1);
}

int run_app(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const ProgramHandoff&) {
        throw;
    } catch (const std::exception& e) {  // huecap::Error and anything the libraries throw
        std::cerr << "huecap: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

int hand_over(const std::string& program, char** argv, const std::string& why) {
    const std::filesystem::path path = find_huecap_program(program);
    if (path.empty()) {
        const std::filesystem::path prefix = install_prefix();
        std::cerr << "huecap: error: " << why << " needs the program " << program << ", which is neither beside "
                  << running_executable().string() << " nor in "
                  << (prefix.empty() ? std::string("<prefix>") : prefix.string()) << "/libexec/huecap"
                  << " (reinstall huecap, or build that target)\n";
        return 1;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::execv(path.c_str(), argv);
    std::cerr << "huecap: error: cannot run " << path.string() << ": " << std::strerror(errno) << "\n";
    return 1;
}

}  // namespace huecap::cli
