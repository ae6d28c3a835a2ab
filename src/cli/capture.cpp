// huecap capture: two camera views of a colour-marker take -> a labelled marker file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "huecap/detect/debug_images.hpp"
#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/detect/marker_detector.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/stereo/frame_source.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/track/capture_session.hpp"
#include "huecap/track/marker_set_tracker_model.hpp"

namespace huecap::cli {

namespace fs = std::filesystem;

namespace {

struct CaptureArgs {
    std::vector<std::string> views;
    std::string left, right, rig, markerset = "paper15", colours, output, debug_dir;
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

// Labelled markers drawn over the left view: what the tracker decided, next to what the
// detector saw.
void write_label_image(const fs::path& dir, const std::string& stem, const cv::Mat& left, const StereoRig& rig,
                       const MarkerSequence& seq, int frame, const MarkerColourSet& colours, const TrackerModel& model) {
    cv::Mat out = left.clone();
    for (int m = 0; m < seq.marker_count(); ++m) {
        if (seq.is_missing(frame, m)) continue;
        const StereoProjection p = project(rig, seq.at(frame, m).cast<double>());
        if (!p.in_left_image) continue;
        const auto& rgb = colours.classes[static_cast<std::size_t>(model.markers[static_cast<std::size_t>(m)].colour_class)].display_srgb;
        const cv::Scalar colour(rgb[2], rgb[1], rgb[0]);
        const cv::Point at(static_cast<int>(std::lround(p.left.x())), static_cast<int>(std::lround(p.left.y())));
        cv::circle(out, at, 6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        cv::putText(out, seq.names[static_cast<std::size_t>(m)], at + cv::Point(8, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(out, seq.names[static_cast<std::size_t>(m)], at + cv::Point(8, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    colour, 1, cv::LINE_AA);
    }
    const fs::path file = dir / (stem + "_labels.png");
    if (!cv::imwrite(file.string(), out)) throw Error("cannot write " + file.string());
}

int longest_gap(const MarkerSequence& seq, int m) {
    int longest = 0, run = 0;
    for (int f = 0; f < seq.frame_count(); ++f) {
        run = seq.is_missing(f, m) ? run + 1 : 0;
        longest = std::max(longest, run);
    }
    return longest;
}

void run(const CaptureArgs& a) {
    // Check everything cheap before the long part.
    const std::string ext = lower_extension(a.output);
    if (ext != ".trc" && ext != ".c3d" && ext != ".csv")
        throw Error(a.output + ": capture writes .trc, .c3d or .csv");
    const StereoRig rig = load_rig(a.rig);
    const MarkerSet set = find_marker_set(a.markerset);
    const MarkerColourSet colours = a.colours.empty() ? default_marker_colours() : load_marker_colours(a.colours);
    const std::vector<std::string> optional_markers = optional_marker_names(set);
    const TrackerModel model = tracker_model_from_marker_set(set, colours);
    CaptureOptions options;
    if (a.link == "paper") options.link.method = LinkMethod::paper_greedy;
    else if (a.link != "optimal") throw Error("--link '" + a.link + "': expected optimal or paper");
    options.link.row_tolerance_px = a.row_tolerance_px;
    options.max_size_ratio = a.max_size_ratio;
    options.min_size_ratio = a.min_size_ratio;
    DetectorOptions detector_options;
    detector_options.centres = centre_method_by_name(a.centres);

    auto left = open_frame_source(a.left);
    auto right = open_frame_source(a.right);
    double rate = a.rate > 0 ? a.rate : left->fps();
    if (!(rate > 0)) {
        rate = 30.0;
        if (!a.quiet) std::fprintf(stderr, "no frame rate in the input: assuming 30 frames/s (set --rate)\n");
    }
    options.tracker.rate = rate;
    if (!a.debug_dir.empty()) {
        std::error_code ec;
        fs::create_directories(a.debug_dir, ec);
        if (ec) throw Error("cannot create " + a.debug_dir + ": " + ec.message());
    }
    if (!a.quiet) std::fprintf(stderr, "building the colour classifier (%zu classes)\n", colours.classes.size());
    MarkerDetector detector(colours, detector_options);
    CaptureSession session(rig, model, options);

    int total = std::min(left->frame_count(), right->frame_count());
    if (left->frame_count() < 0 || right->frame_count() < 0) total = std::max(left->frame_count(), right->frame_count());
    if (a.max_frames > 0) total = total > 0 ? std::min(total, a.max_frames) : a.max_frames;
    ProgressBar progress(total, a.quiet);
    cv::Mat l, r;
    std::vector<Blob> left_blobs, right_blobs;
    int frame = 0, debug_written = 0, trouble_written = 0;
    bool left_ended = false, right_ended = false;
    while (a.max_frames <= 0 || frame < a.max_frames) {
        left_ended = !left->read(l);
        right_ended = !right->read(r);
        if (left_ended || right_ended) break;
        if (l.cols != rig.width() || l.rows != rig.height() || r.size() != l.size())
            throw Error("frame " + std::to_string(frame + 1) + ": left " + left->last_frame_name() + " is " +
                        std::to_string(l.cols) + "x" + std::to_string(l.rows) + ", right " + right->last_frame_name() +
                        " is " + std::to_string(r.cols) + "x" + std::to_string(r.rows) + ", but the rig is " +
                        std::to_string(rig.width()) + "x" + std::to_string(rig.height()));
        detector.detect(l, left_blobs);
        detector.detect(r, right_blobs);
        const TrackedFrame& tracked = session.add_frame(left_blobs, right_blobs);
        if (!a.debug_dir.empty()) {
            // The first few frames, and a few where markers went missing.
            const long found = std::count_if(tracked.point_of_marker.begin(), tracked.point_of_marker.end(),
                                             [](int p) { return p >= 0; });
            const bool trouble = found < static_cast<long>(model.markers.size() - optional_markers.size());
            if (debug_written < a.debug_count || (trouble && trouble_written < a.debug_count)) {
                char stem[32];
                std::snprintf(stem, sizeof stem, "frame%05d", frame + 1);
                write_detection_debug_images(a.debug_dir, std::string(stem) + "_left", l, left_blobs, detector);
                write_detection_debug_images(a.debug_dir, std::string(stem) + "_right", r, right_blobs, detector);
                write_label_image(a.debug_dir, stem, l, rig, session.sequence(), frame, colours, model);
                if (debug_written < a.debug_count) ++debug_written;
                else ++trouble_written;
            }
        }
        ++frame;
        progress.update(frame);
    }
    progress.finish();
    if (frame == 0) throw Error("no frames read from " + a.left + " and " + a.right);
    if (!a.quiet && (left_ended != right_ended))
        std::fprintf(stderr, "note: the %s view has more frames; the extra ones were ignored\n", left_ended ? "right" : "left");

    const MarkerSequence seq = session.result(optional_markers);
    write_markers(seq, a.output);

    const CaptureStats& st = session.stats();
    std::printf("frames: %d at %.3g frames/s\n", st.frames, rate);
    std::printf("blobs per frame: left %.1f, right %.1f; 3-D points per frame %.1f (%.2f per frame dropped as merged or half hidden)\n",
                double(st.left_blobs) / st.frames, double(st.right_blobs) / st.frames, double(st.points) / st.frames,
                double(st.rejected_size) / st.frames);
    std::printf("markers found per frame: %.1f of %d\n", st.markers_per_frame(), seq.marker_count());
    std::printf("mean row mismatch: %.3f px; mean depth resolution (eq. 11): %.0f mm\n", st.mean_row_mismatch_px(),
                1000 * st.mean_depth_resolution_m());
    std::printf("%-14s %8s %6s %12s\n", "marker", "found", "gaps", "longest gap");
    for (int m = 0; m < seq.marker_count(); ++m) {
        int missing = 0;
        for (int f = 0; f < seq.frame_count(); ++f) missing += seq.is_missing(f, m) ? 1 : 0;
        int gaps = 0;
        for (int f = 0; f < seq.frame_count(); ++f)
            if (seq.is_missing(f, m) && (f == 0 || !seq.is_missing(f - 1, m))) ++gaps;
        std::printf("%-14s %7.1f%% %6d %12d\n", seq.names[static_cast<std::size_t>(m)].c_str(),
                    100.0 * (seq.frame_count() - missing) / seq.frame_count(), gaps, longest_gap(seq, m));
    }
    std::printf("wrote %s (%d markers, %d frames)\n", a.output.c_str(), seq.marker_count(), seq.frame_count());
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
