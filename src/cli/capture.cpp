// huecap capture: two camera views of a colour-marker take -> a labelled marker file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "huecap/capture/debug_frames.hpp"
#include "huecap/capture/label_report.hpp"
#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"

namespace huecap::cli {

namespace {

struct CaptureArgs {
    std::vector<std::string> views;
    std::string left, right, rig, markerset = "paper15", colours, output, debug_dir, report;
    std::string centres = "components", link = "optimal";
    double row_tolerance_px = 2.0;
    double max_size_ratio = CaptureOptions{}.max_size_ratio;
    double min_size_ratio = CaptureOptions{}.min_size_ratio;
    double rate = 0.0;
    int max_frames = 0;
    int debug_count = 3;
    bool quiet = false;
};

class ProgressBar {
public:
    ProgressBar(int total, bool quiet) : total_(total), quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
    void update(int done) {
        if (quiet_) return;
        const auto now = std::chrono::steady_clock::now();
        if (done != total_ && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        const double seconds = std::chrono::duration<double>(now - start_).count();
        const double fps = seconds > 0 ? done / seconds : 0.0;
        if (total_ > 0) {
            const int width = 30, filled = std::min(width, done * width / std::max(1, total_));
            std::fprintf(stderr, "\rcapture [%s%s] %d/%d frames, %.1f frames/s ", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                         std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total_, fps);
        } else {
            std::fprintf(stderr, "\rcapture: %d frames, %.1f frames/s ", done, fps);
        }
    }
    void finish() {
        if (!quiet_) std::fprintf(stderr, "\n");
    }

private:
    int total_;
    bool quiet_;
    std::chrono::steady_clock::time_point start_, last_{};
};

void print_summary(const CaptureResult& r, double rate) {
    const CaptureStats& st = r.stats;
    std::printf("frames: %d at %.3g frames/s\n", st.frames, rate);
    std::printf("blobs per frame: left %.1f, right %.1f; 3-D points per frame %.1f (%.2f per frame dropped as merged or half hidden)\n",
                double(st.left_blobs) / st.frames, double(st.right_blobs) / st.frames, double(st.points) / st.frames,
                double(st.rejected_size) / st.frames);
    std::printf("markers found per frame: %.1f of %zu; unlabelled points kept: %.2f per frame\n", st.markers_per_frame(),
                r.report.size(), double(st.unlabelled) / st.frames);
    std::printf("mean row mismatch: %.3f px; mean depth resolution (eq. 11): %.0f mm\n", st.mean_row_mismatch_px(),
                1000 * st.mean_depth_resolution_m());
    std::printf("%-14s %8s %9s %11s %6s %12s %9s\n", "marker", "found", "labelled", "unlabelled", "gaps", "longest gap",
                "repaired");
    for (const MarkerCaptureReport& m : r.report)
        std::printf("%-14s %7.1f%% %9d %11d %6d %12d %9d\n", m.name.c_str(), 100.0 * m.found_fraction(), m.found, m.missing,
                    m.gaps, m.longest_gap, m.swaps_repaired);
}

void run(const CaptureArgs& a) {
    // Check everything cheap before the long part.
    const std::string ext = lower_extension(a.output);
    if (ext != ".trc" && ext != ".c3d" && ext != ".csv")
        throw Error(a.output + ": capture writes .trc, .c3d or .csv");
    if (!a.report.empty() && lower_extension(a.report) != ".json") throw Error(a.report + ": --report writes .json");
    const StereoRig rig = load_rig(a.rig);
    const MarkerSet set = find_marker_set(a.markerset);
    const MarkerColourSet colours = a.colours.empty() ? default_marker_colours() : load_marker_colours(a.colours);
    StereoCaptureOptions options;
    if (a.link == "paper") options.session.link.method = LinkMethod::paper_greedy;
    else if (a.link != "optimal") throw Error("--link '" + a.link + "': expected optimal or paper");
    options.session.link.row_tolerance_px = a.row_tolerance_px;
    options.session.max_size_ratio = a.max_size_ratio;
    options.session.min_size_ratio = a.min_size_ratio;
    options.detector.centres = centre_method_by_name(a.centres);

    auto left = open_frame_source(a.left, a.max_frames);
    auto right = open_frame_source(a.right, a.max_frames);
    double rate = take_frame_rate(a.rate, *left);
    if (!(rate > 0)) {
        rate = 30.0;
        if (!a.quiet) std::fprintf(stderr, "no frame rate in the input: assuming 30 frames/s (set --rate)\n");
    }
    options.session.tracker.rate = rate;
    std::unique_ptr<DebugFrameWriter> debug;
    if (!a.debug_dir.empty()) debug = std::make_unique<DebugFrameWriter>(a.debug_dir, a.debug_count);
    if (!a.quiet) std::fprintf(stderr, "building the colour classifier (%zu classes)\n", colours.classes.size());
    StereoCapture capture(rig, set, colours, options);

    ProgressBar progress(expected_frame_count(*left, *right, a.max_frames), a.quiet);
    const CaptureResult result = capture_take(*left, *right, capture, [&](const CaptureFrameView& frame) {
        if (debug) (*debug)(frame);
        progress.update(frame.index + 1);
    });
    progress.finish();
    // Views of different lengths are not two views of one take (or one was cut): refuse, write nothing.
    if (!result.longer_view.empty()) {
        const bool left_longer = result.longer_view == "left";
        throw Error("the " + result.longer_view + " view (" + (left_longer ? a.left : a.right) + ") has more frames than the " +
                    (left_longer ? "right" : "left") + " view (" + (left_longer ? a.right : a.left) + "), which ended after " +
                    std::to_string(result.stats.frames) + ": give two views of one take, of the same length");
    }

    write_markers(result.markers, a.output);
    if (!a.report.empty()) write_label_report(result, rate, a.report);
    print_summary(result, rate);
    std::printf("wrote %s (%zu markers and %d unlabelled trajectories, %d frames)\n", a.output.c_str(), result.report.size(),
                result.markers.marker_count() - static_cast<int>(result.report.size()), result.markers.frame_count());
    if (!a.report.empty()) std::printf("wrote %s (label report)\n", a.report.c_str());
}

}  // namespace

void add_capture_command(CLI::App& app) {
    auto a = std::make_shared<CaptureArgs>();
    CLI::App* cmd = app.add_subcommand(
        "capture",
        "Find the colour markers in two camera views, link and triangulate them, track and label\n"
        "them, and write a marker file (TRC, C3D or CSV; metres, Y up).\n"
        "L and R are video files or image sequences (a folder or a quoted glob), paired by frame index.\n"
        "Example: huecap capture --left take/left.mp4 --right take/right.mp4 --rig take/rig.json -o take/markers.trc");
    cmd->add_option("--left", a->left, "Left view: video, folder or glob");
    cmd->add_option("--right", a->right, "Right view: video, folder or glob");
    cmd->add_option("views", a->views, "LEFT RIGHT, as an alternative to --left and --right")->expected(2);
    cmd->add_option("--rig", a->rig, "Rig file (huecap calibrate, huecap synth)")->required();
    cmd->add_option("--markerset", a->markerset, "Marker set: a shipped name or a .json file")->capture_default_str();
    cmd->add_option("--colours", a->colours, "Marker colour classes (default: skeletons/marker_colours.json)");
    cmd->add_option("--centres", a->centres, "Marker centres: components or paper (the paper's marker table)")
        ->capture_default_str()->check(CLI::IsMember({"components", "paper"}));
    cmd->add_option("--link", a->link, "Left/right matching: optimal (global assignment) or paper (greedy nearest)")
        ->capture_default_str()->check(CLI::IsMember({"optimal", "paper"}));
    cmd->add_option("--row-tolerance", a->row_tolerance_px, "Rectified rows of a match must agree within this (px)")
        ->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("--max-size", a->max_size_ratio,
                    "Drop a match whose blob, scaled by depth, is this much larger than the frame's median\n"
                    "(two markers merged into one blob); 0 turns the test off")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    cmd->add_option("--min-size", a->min_size_ratio,
                    "Drop a match whose blob, scaled by depth, is this much smaller than the median (mostly hidden)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    cmd->add_option("--rate", a->rate, "Frames per second (default: from the video, else 30)")->check(CLI::PositiveNumber);
    cmd->add_option("--frames", a->max_frames, "Stop after this many frames")->check(CLI::PositiveNumber);
    cmd->add_option("--debug-frames", a->debug_dir, "Write class masks, detected centres and labels for a few frames here");
    cmd->add_option("--debug-count", a->debug_count, "How many frames --debug-frames writes (and as many with missing markers)")
        ->capture_default_str()->check(CLI::NonNegativeNumber);
    cmd->add_option("--report", a->report, "Write the label report (per marker: frames labelled, unlabelled, repaired) as JSON");
    cmd->add_flag("-q,--quiet", a->quiet, "No progress bar");
    cmd->add_option("-o,--output", a->output, "Marker file to write: .trc, .c3d or .csv")->required();
    cmd->callback([a] {
        if (!a->views.empty()) {
            if (!a->left.empty() || !a->right.empty()) throw Error("give the views either as LEFT RIGHT or with --left and --right");
            a->left = a->views[0];
            a->right = a->views[1];
        }
        if (a->left.empty() || a->right.empty()) throw Error("capture needs both views: --left L --right R (or LEFT RIGHT)");
        run(*a);
    });
}

}  // namespace huecap::cli
