#pragma once
// `--onto RIG [--map MAP.json]`, shared by `huecap convert` and `huecap solve`: the motion is
// retargeted onto a rig file's skeleton (src/import) before it is written.
#include <CLI/CLI.hpp>

#include <string>

#include "huecap/clip.hpp"

namespace huecap::cli {

struct OntoOptions {
    std::string rig;  // empty: no retargeting
    std::string map;  // empty: built-in name maps (skeletons/maps)
};

void add_onto_options(CLI::App& command, OntoOptions& options);

// The motion itself when no --onto was given; otherwise retargeted, with a one-line summary on
// stdout unless `quiet`. Throws Error.
Clip apply_onto(const Clip& motion, const OntoOptions& options, bool quiet = false);

}  // namespace huecap::cli
