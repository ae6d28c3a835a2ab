#pragma once
// The end-to-end demo (`huecap demo`): a motion filmed with the paper's rig into two MP4 videos,
// captured from those videos, solved onto paper15, written (BVH, GLB, bend-angle CSV), previewed
// (MP4 and contact sheet) and judged against the ground truth, with the time of each stage.
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "huecap/solve/fit_report.hpp"
#include "huecap/synth/accuracy.hpp"

namespace huecap::synth {

struct DemoOptions {
    std::string motion = "builtin:walk";  // builtin:walk, builtin:squat or a motion file
    double seconds = 3.0;                 // length of the take
    double noise = 1.5;                   // sensor noise, 8-bit levels
    // On the captured markers before the solve (0: off): the temporal solve smooths as the
    // noise asks, and a low pass on top only rounds motion off.
    double lowpass_hz = 0.0;
    // Truth samples count as visible when both cameras see this much of the ball.
    double visible_fraction = 0.9;
};

struct DemoResult {
    std::string name;  // what the outputs are named after: walk for builtin:walk, 131_01 for 131_01.bvh
    int frames = 0;
    double rate = 0.0;
    ChainAccuracy accuracy;
    FitReport report;  // the solve's, with jitter per joint and foot slide in stance
    std::vector<std::pair<std::string, double>> stage_seconds;  // in the order they ran
};

// Progress of a stage: (stage, frames done, frames in all).
using DemoProgress = std::function<void(const std::string& stage, int done, int total)>;

// Writes take/ (left.mp4, right.mp4, rig.json, truth files, markers.trc), NAME.bvh, NAME.glb,
// bend_angles.csv, contacts.csv, preview.mp4 and contact_sheet.png into `folder`.
DemoResult run_demo(const DemoOptions& options, const std::filesystem::path& folder, const DemoProgress& progress = {});

}  // namespace huecap::synth
