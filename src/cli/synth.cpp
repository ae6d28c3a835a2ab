// huecap synth: a synthetic stereo capture of a motion, with its ground truth.
#include <cstdio>

#include "commands.hpp"
#include "huecap/error.hpp"
#include "huecap/io/read.hpp"
#include "huecap/synth/synth.hpp"
#include "huecap/stereo/rig.hpp"

namespace huecap::cli {

namespace {

struct SynthArgs {
    std::string motion, output, rig;
    synth::SynthOptions options;
    bool png = false;
    int crf = 12;
    int supersample = 1;
};

void progress_bar(int done, int total) {
    const int width = 30, filled = total ? width * done / total : width;
    std::fprintf(stderr, "\rsynth: [%s%s] %d/%d frames", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
}

void run(SynthArgs& a) {
    const Clip motion = read_motion(a.motion);
    if (!a.rig.empty()) {
        a.options.rig = load_rig(a.rig);
        a.options.place_rig = false;
    }
    a.options.quality.supersample = a.supersample;
    const synth::SynthPlan plan = synth::plan_synth(motion, a.options);
    synth::SynthOutput out;
    out.video = !a.png;
    out.crf = a.crf;
    out.progress = progress_bar;
    const auto s = synth::write_synth_take(plan, a.options, out, a.output);
    std::printf("wrote %s: %d stereo frames at %.4g fps (%s), rig.json, truth_markers.trc, truth.bvh, "
                "truth_visibility.csv\n",
                a.output.c_str(), s.frames, plan.truth.rate, a.png ? "left/, right/ PNG" : "left.mp4, right.mp4");
    std::printf("actor at %.2f m mean depth; %.1f %% of marker samples seen whole by both cameras; %.1f s\n",
                s.mean_depth_m, 100.0 * s.visible_fraction, s.seconds);
}

}  // namespace

void add_synth_command(CLI::App& app) {
    auto args = std::make_shared<SynthArgs>();
    CLI::App* cmd = app.add_subcommand(
        "synth",
        "Synthetic stereo capture: films an actor wearing the paper15 colour markers with both cameras\n"
        "of a rig and writes left.mp4, right.mp4 (or PNG folders), rig.json and the ground truth\n"
        "(truth_markers.trc, truth.bvh, truth_visibility.csv).\n"
        "Example: huecap synth builtin:walk -o take/ && huecap capture --left take/left.mp4 --right take/right.mp4 --rig take/rig.json -o take/markers.trc");
    cmd->add_option("motion", args->motion, "motion: a .bvh file, builtin:walk or builtin:squat")->required();
    cmd->add_option("-o,--output", args->output, "folder for the take")->required();
    cmd->add_option("--rig", args->rig, "rig.json to film with, its pose as given (default: the paper's rig, placed)");
    auto& o = args->options;
    cmd->add_option("--distance", o.distance, "metres from the rig to the middle of the actor's path")->capture_default_str();
    cmd->add_option("--approach", o.approach_deg, "degrees between the actor's path and the rig's axis")->capture_default_str();
    cmd->add_option("--camera-height", o.camera_height, "rig height above the floor, metres")->capture_default_str();
    cmd->add_option("--rate", o.rate, "output frames per second (source frames are picked)")->capture_default_str();
    cmd->add_option("--seconds", o.max_seconds, "take at most this much of the motion (0: all)")->capture_default_str();
    cmd->add_option("--body-height", o.body_height, "scale a non-paper15 motion to this height, metres")->capture_default_str();
    cmd->add_option("--marker-radius", o.marker_radius, "marker ball radius, metres")->capture_default_str();
    cmd->add_option("--noise", o.noise_sigma, "sensor noise, standard deviation in 8-bit levels")->capture_default_str();
    cmd->add_option("--blur", o.blur_sigma_px, "optical blur, Gaussian sigma in pixels")->capture_default_str();
    cmd->add_flag("--clutter", o.clutter, "boxes of random colours behind the actor");
    cmd->add_option("--seed", o.seed, "random seed for noise and clutter")->capture_default_str();
    cmd->add_option("--crf", args->crf, "video compression, x264 CRF (0 lossless, 51 worst)")->capture_default_str()->check(CLI::Range(0, 51));
    cmd->add_option("--supersample", args->supersample, "render N x N samples per pixel on top of 4x MSAA")->capture_default_str()->check(CLI::Range(1, 4));
    cmd->add_flag("--png", args->png, "write left/ and right/ PNG sequences instead of MP4");
    cmd->callback([args] { run(*args); });
}

}  // namespace huecap::cli
