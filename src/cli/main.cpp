// huecap: colour-marker stereo motion capture to BVH and glTF.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands.hpp"
#include "huecap/error.hpp"

int main(int argc, char** argv) {
    CLI::App app{
        "huecap: colour-marker stereo motion capture to BVH and glTF.\n"
        "Finds coloured markers in two camera views, triangulates and tracks them, solves a\n"
        "skeleton and writes BVH (Blender) and glTF/GLB (game engines). Marker files from\n"
        "Vicon, Qualisys, OptiTrack and OpenSim (C3D, TRC, CSV) enter at the solver.",
        "huecap"};
    app.set_version_flag("--version", "huecap 0.1.0");
    app.require_subcommand(1);
    // Subcommands (one file each in src/cli/).
    huecap::cli::add_calibrate_command(app);
    huecap::cli::add_rig_command(app);
    huecap::cli::add_capture_command(app);
    huecap::cli::add_info_command(app);
    huecap::cli::add_convert_command(app);
    huecap::cli::add_synth_command(app);
    huecap::cli::add_render_command(app);
    huecap::cli::add_demo_command(app);
    huecap::cli::add_solve_command(app);
    huecap::cli::add_batch_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const huecap::Error& e) {
        std::cerr << "huecap: error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "huecap: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
