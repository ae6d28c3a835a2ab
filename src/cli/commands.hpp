#pragma once
// One function per subcommand, each in its own file in src/cli/. A subcommand registers its
// options and a callback that does the work; errors are thrown as huecap::Error.
#include <CLI/CLI.hpp>

namespace huecap::cli {

void add_calibrate_command(CLI::App& app);
void add_rig_command(CLI::App& app);
void add_capture_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_batch_command(CLI::App& app);

}  // namespace huecap::cli
