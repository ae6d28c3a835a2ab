#pragma once
// Input options shared by `huecap info` and `huecap convert`: how marker files (C3D) and motion
// files (BVH, which name no unit) are read, and reading either kind by its name.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/io/read.hpp"
#include "huecap/marker_sequence.hpp"

namespace huecap::cli {

struct InputOptions {
    double input_scale = 0;   // metres per BVH unit; 0 when not given
    std::string input_units;  // m, cm, mm, in, cmu; empty when not given
    bool zero_is_missing = false;
    bool keep_non_markers = false;
    bool keep_prefixes = false;
    double rate = 0;          // frames per second for assimp input (FBX, glTF, Collada); 0: the file's

    // The unit BVH lengths are read in: the --input-units name, "x<scale>" or "" when neither.
    std::string motion_units() const;
};

void add_input_options(CLI::App& command, InputOptions& options);

struct LoadedInput {
    bool is_markers = false;
    MarkerSequence markers;
    Clip clip;             // a motion's poses, unless only its summary was asked for
    MotionSummary motion;  // a motion's summary
    std::vector<std::string> warnings;  // what the reader assumed or repaired
};

// Markers for .c3d/.trc/.csv, a motion for anything else (read_motion decides). Throws Error
// when an option does not fit the input (--input-scale for a marker file, C3D options for a
// BVH file) or the file is unreadable.
// With `poses` false a motion is only summarised (`huecap info`): a BVH file's rotations are not
// composed and `clip` stays empty.
LoadedInput load_input(const std::string& path, const InputOptions& options, bool poses = true);

}  // namespace huecap::cli
