#include "huecap/synth/demo.hpp"

#include <algorithm>
#include <chrono>

#include "huecap/capture/stereo_capture.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"
#include "huecap/render/frame_output.hpp"
#include "huecap/render/overlay.hpp"
#include "huecap/render/take_render.hpp"
#include "huecap/solve/foot_contacts.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/stereo/point_uncertainty.hpp"

namespace huecap::synth {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool is_sheet_frame(const std::vector<int>& sheet_frames, int frame) {
    return std::find(sheet_frames.begin(), sheet_frames.end(), frame) != sheet_frames.end();
}

// The solved skeleton, followed as it walks, with its ankle trails and knee angles: preview.mp4,
// and the pictures of `sheet_frames` under the camera views in the contact sheet.
void write_preview(const Clip& clip, const std::vector<int>& sheet_frames, const std::vector<cv::Mat>& views,
                   const fs::path& folder) {
    render::TakeRenderOptions view;
    view.width = 640;  // 4:3 like the cameras, for the contact sheet
    view.height = 480;
    view.follow_root = true;  // a walk crosses metres: keep the body large in the picture
    view.trail_joints = {"l_ankle", "r_ankle"};
    view.angles = {"l_knee_flexion", "r_knee_flexion"};
    render::TakeRenderer preview(clip, view);
    render::VideoFileWriter video(folder / "preview.mp4", view.width, view.height, {clip.rate, 20, "veryfast"});
    std::vector<cv::Mat> cells, solved;
    for (int i = 0; i < preview.frame_count(); ++i) {
        cv::Mat image = preview.render(i);
        video.write(image);
        if (is_sheet_frame(sheet_frames, i)) solved.push_back(image);
    }
    video.close();
    for (std::size_t i = 0; i < views.size(); ++i) {
        cv::Mat v = views[i].clone();
        render::draw_overlay(v, {"left camera, frame " + std::to_string(sheet_frames[i] + 1)});
        cells.push_back(v);
    }
    cells.insert(cells.end(), solved.begin(), solved.end());
    render::write_image(render::contact_sheet(cells, 4, 400), folder / "contact_sheet.png");
}

}  // namespace

DemoResult run_demo(const DemoOptions& o, const fs::path& folder, const DemoProgress& progress) {
    const fs::path take_dir = folder / "take";
    fs::create_directories(take_dir);
    DemoResult result;
    result.name = o.motion.rfind("builtin:", 0) == 0 ? o.motion.substr(8) : fs::path(o.motion).stem().string();
    const auto report = [&](const char* stage, int done, int total) {
        if (progress) progress(stage, done, total);
    };

    // 1. Synthetic stereo capture.
    auto t = Clock::now();
    SynthOptions synth_options;
    synth_options.max_seconds = o.seconds;
    synth_options.noise_sigma = o.noise;
    const SynthPlan plan = plan_synth(read_motion(o.motion), synth_options);
    SynthOutput synth_out;
    synth_out.progress = [&](int done, int total) { report("synth", done, total); };
    const SynthSummary summary = write_synth_take(plan, synth_options, synth_out, take_dir);
    result.frames = plan.truth.frame_count();
    result.rate = plan.truth.rate;
    result.stage_seconds.emplace_back("synth (render both views, encode MP4)", since(t));

    // 2. Capture from the two videos.
    t = Clock::now();
    const MarkerSet set = find_marker_set("paper15");
    StereoCaptureOptions capture_options;
    capture_options.session.tracker.rate = plan.truth.rate;
    const StereoRig rig = load_rig(take_dir / "rig.json");
    StereoCapture capture(rig, set, default_marker_colours(), capture_options);
    auto left = open_frame_source((take_dir / "left.mp4").string());
    auto right = open_frame_source((take_dir / "right.mp4").string());
    const int n = result.frames;
    const std::vector<int> sheet_frames{0, n / 4, n / 2, 3 * n / 4};
    std::vector<cv::Mat> sheet_views;
    const CaptureResult captured = capture_take(*left, *right, capture, [&](const CaptureFrameView& frame) {
        if (is_sheet_frame(sheet_frames, frame.index)) sheet_views.push_back(frame.left().clone());
        report("capture", frame.index + 1, n);
    });
    write_markers(captured.markers, take_dir / "markers.trc");
    result.stage_seconds.emplace_back("capture (decode, detect, link, track)", since(t));

    // 3. Solve and export.
    t = Clock::now();
    SolveOptions solve_options;
    solve_options.lowpass_hz = o.lowpass_hz;
    solve_options.stereo = stereo_uncertainty(rig);  // each marker weighed by its covariance from the rig
    const SolveResult solved = solve_markers(captured.markers, set, find_skeleton_template("paper15"), solve_options);
    result.stage_seconds.emplace_back(
        o.lowpass_hz > 0 ? "solve (low pass, bone lengths, IK)" : "solve (joint targets, bone lengths, IK)", since(t));
    t = Clock::now();
    write_bvh(solved.clip, folder / (result.name + ".bvh"));
    write_gltf(solved.clip, folder / (result.name + ".glb"));
    write_bend_angles_csv(solved.angles, solved.clip.rate, solved.clip.first_frame, folder / "bend_angles.csv");
    write_contacts_csv(solved.contacts, solved.clip.rate, solved.clip.first_frame, folder / "contacts.csv");
    result.report = solved.report;
    result.stage_seconds.emplace_back("export (BVH, GLB, bend-angle and contact CSV)", since(t));

    // 4. Preview video and contact sheet.
    t = Clock::now();
    write_preview(solved.clip, sheet_frames, sheet_views, folder);
    result.stage_seconds.emplace_back("preview MP4 and contact sheet", since(t));

    // 5. Accuracy: the solved paper15 joints against the source motion's joints under the truth
    // markers, so a motion on any skeleton (CMU, Mixamo) is judged like the built-in ones.
    result.accuracy = judge_synth_take(plan, summary.visibility, captured.markers, solved.clip, o.visible_fraction);
    return result;
}

}  // namespace huecap::synth
