// huecap demo: the whole chain on a built-in walk (or any motion file), with its accuracy against
// the ground truth.
//   synth (paper rig, actor 4-8 m) -> capture (detect, link, triangulate, track) -> solve
//   -> BVH, GLB, bend-angle CSV -> preview MP4 and contact sheet -> accuracy table.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"
#include "huecap/render/accuracy.hpp"
#include "huecap/render/frame_output.hpp"
#include "huecap/render/overlay.hpp"
#include "huecap/render/synth.hpp"
#include "huecap/render/take_render.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/stereo/point_uncertainty.hpp"

namespace huecap::cli {

namespace fs = std::filesystem;

namespace {

struct DemoArgs {
    std::string output = "out";
    std::string motion = "builtin:walk";
    double seconds = 3.0;
    double noise = 1.5;
    double lowpass_hz = 0.0;  // the temporal solve smooths as the noise asks; a low pass on top only rounds motion off
};

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void run(const DemoArgs& a) {
    const auto start = Clock::now();
    const fs::path out = a.output, take_dir = out / "take";
    fs::create_directories(take_dir);
    std::vector<std::pair<std::string, double>> times;

    // 1. Synthetic stereo capture.
    auto t = Clock::now();
    render::SynthOptions synth;
    synth.max_seconds = a.seconds;
    synth.noise_sigma = a.noise;
    const render::SynthPlan plan = render::plan_synth(read_motion(a.motion), synth);
    render::SynthOutput synth_out;
    synth_out.progress = [](int done, int total) { std::fprintf(stderr, "\rdemo: synth %d/%d stereo frames", done, total); };
    const render::SynthSummary summary = render::write_synth_take(plan, synth, synth_out, take_dir);
    std::fprintf(stderr, "\n");
    times.emplace_back("synth (render both views, encode MP4)", since(t));

    // 2. Capture: decode, detect, link, triangulate, track.
    t = Clock::now();
    const StereoRig rig = load_rig(take_dir / "rig.json");
    const MarkerSet set = find_marker_set("paper15");
    const MarkerColourSet colours = default_marker_colours();
    StereoCaptureOptions capture_options;
    capture_options.session.tracker.rate = plan.truth.rate;
    StereoCapture capture(rig, set, colours, capture_options);
    auto left = open_frame_source((take_dir / "left.mp4").string());
    auto right = open_frame_source((take_dir / "right.mp4").string());
    std::vector<cv::Mat> sheet_views;
    const int n = plan.truth.frame_count();
    const std::vector<int> sheet_frames{0, n / 4, n / 2, 3 * n / 4};
    const CaptureResult result = capture_take(*left, *right, capture, [&](const CaptureFrameView& frame) {
        if (std::find(sheet_frames.begin(), sheet_frames.end(), frame.index) != sheet_frames.end())
            sheet_views.push_back(frame.left.clone());
        std::fprintf(stderr, "\rdemo: capture %d/%d frames", frame.index + 1, n);
    });
    std::fprintf(stderr, "\n");
    const MarkerSequence& captured = result.markers;
    write_markers(captured, take_dir / "markers.trc");
    times.emplace_back("capture (decode, detect, link, track)", since(t));

    // 3. Solve and export.
    t = Clock::now();
    SolveOptions solve_options;
    solve_options.lowpass_hz = a.lowpass_hz;
    solve_options.stereo = stereo_uncertainty(rig);  // each marker weighed by its covariance from the rig
    const SolveResult solved = solve_markers(captured, set, find_skeleton_template("paper15"), solve_options);
    times.emplace_back(a.lowpass_hz > 0 ? "solve (low pass, bone lengths, IK)" : "solve (joint targets, bone lengths, IK)", since(t));
    t = Clock::now();
    // Named after the motion: walk.bvh for builtin:walk, 131_01.bvh for 131_01.bvh.
    const std::string name = a.motion.rfind("builtin:", 0) == 0 ? a.motion.substr(8) : fs::path(a.motion).stem().string();
    write_bvh(solved.clip, out / (name + ".bvh"));
    write_gltf(solved.clip, out / (name + ".glb"));
    write_bend_angles_csv(solved.angles, solved.clip.rate, solved.clip.first_frame, out / "bend_angles.csv");
    write_contacts_csv(solved.contacts, solved.clip.rate, solved.clip.first_frame, out / "contacts.csv");
    times.emplace_back("export (BVH, GLB, bend-angle CSV)", since(t));

    // 4. Preview video and contact sheet.
    t = Clock::now();
    render::TakeRenderOptions view;
    view.width = 640;  // 4:3 like the cameras, for the contact sheet
    view.height = 480;
    view.follow_root = true;  // a walk crosses metres: keep the body large in the picture
    view.trail_joints = {"l_ankle", "r_ankle"};
    view.angles = {"l_knee_flexion", "r_knee_flexion"};
    render::TakeRenderer preview(solved.clip, view);
    render::VideoFileWriter video(out / "preview.mp4", view.width, view.height, {solved.clip.rate, 20, "veryfast"});
    std::vector<cv::Mat> sheet_solved;
    for (int i = 0; i < preview.frame_count(); ++i) {
        cv::Mat image = preview.render(i);
        video.write(image);
        if (std::find(sheet_frames.begin(), sheet_frames.end(), i) != sheet_frames.end()) sheet_solved.push_back(image);
    }
    video.close();
    std::vector<cv::Mat> cells;
    for (std::size_t i = 0; i < sheet_views.size(); ++i) {
        cv::Mat v = sheet_views[i].clone();
        render::draw_overlay(v, {"left camera, frame " + std::to_string(sheet_frames[i] + 1)});
        cells.push_back(v);
    }
    cells.insert(cells.end(), sheet_solved.begin(), sheet_solved.end());
    render::write_image(render::contact_sheet(cells, 4, 400), out / "contact_sheet.png");
    times.emplace_back("preview MP4 and contact sheet", since(t));

    // 5. Accuracy against the ground truth.
    const render::MarkerAccuracy ma = render::compare_markers(captured, plan.truth);
    // The solved paper15 joints against the source motion's joints under the truth markers, so a
    // motion on any skeleton (CMU, Mixamo) is judged like the built-in ones.
    const render::MotionAccuracy mo = render::compare_with_synth_truth(solved.clip, plan);
    std::size_t worst = 0;
    for (std::size_t j = 1; j < mo.rms_mm_per_joint.size(); ++j)
        if (!(mo.rms_mm_per_joint[j] <= mo.rms_mm_per_joint[worst])) worst = j;
    long visible = 0, visible_found = 0;
    for (int f = 0; f < n; ++f)
        for (int m = 0; m < plan.truth.marker_count(); ++m) {
            const std::size_t k = static_cast<std::size_t>(f) * plan.truth.marker_count() + m;
            if (summary.left_visible[k] < 0.9 || summary.right_visible[k] < 0.9) continue;
            ++visible;
            const int c = captured.find(plan.truth.names[m]);
            if (c >= 0 && !captured.is_missing(f, c)) ++visible_found;
        }
    const double dz = render::depth_resolution_m(rig.disparity_constant(), summary.mean_depth_m);

    std::printf("\nhuecap demo: %s, %d frames at %.0f fps, paper rig (640x480, f 8 mm, b 240 mm)\n", a.motion.c_str(), n,
                plan.truth.rate);
    std::printf("  outputs in %s: take/ (left.mp4, right.mp4, rig.json, truth, markers.trc), %s.bvh, %s.glb,\n"
                "  bend_angles.csv, contacts.csv, preview.mp4, contact_sheet.png\n\n", out.string().c_str(), name.c_str(), name.c_str());
    std::printf("  %-44s %10s\n", "accuracy against the ground truth", "");
    std::printf("  %-44s %10.2f m\n", "mean actor depth", summary.mean_depth_m);
    std::printf("  %-44s %10.1f mm\n", "depth resolution at that depth (eq. 11)", 1000 * dz);
    std::printf("  %-44s %10.1f mm\n", "3-D marker RMS error", ma.rms_mm);
    std::printf("  %-44s %10.1f mm\n", "3-D marker max error", ma.max_mm);
    std::printf("  %-44s %10.2f\n", "marker RMS / depth resolution", ma.rms_mm / (1000 * dz));
    std::printf("  %-44s %9.1f %%\n", "visible markers captured (seen by both)", visible ? 100.0 * visible_found / visible : 0.0);
    std::printf("  %-44s %10ld of %ld\n", "mislabelled marker samples", ma.mislabelled, ma.samples);
    std::printf("  %-44s %10.1f mm\n", "joint position RMS error (solved skeleton)", mo.joint_rms_mm);
    std::printf("  %-44s %10.1f mm\n", ("worst joint (" + mo.joint_names[worst] + ")").c_str(), mo.rms_mm_per_joint[worst]);
    std::printf("  %-44s %10.2f deg\n", "knee flexion RMS error", mo.knee_rms_deg);
    std::printf("  %-44s %10.2f deg\n", "elbow flexion RMS error", mo.elbow_rms_deg);
    const auto jitter = std::max_element(solved.report.jitter.begin(), solved.report.jitter.end(),
                                         [](const JointJitter& x, const JointJitter& y) { return x.rms_acceleration < y.rms_acceleration; });
    if (jitter != solved.report.jitter.end())
        std::printf("  %-44s %8.2f m/s^2\n", ("highest jitter, RMS acceleration (" + jitter->joint + ")").c_str(), jitter->rms_acceleration);
    for (const auto& foot : solved.report.feet)
        std::printf("  %-44s %6.3f / %.3f m/s\n", (foot.foot + " foot slide in stance, ankle / toe (" + std::to_string(foot.stance_frames) + " frames)").c_str(),
                    foot.ankle_speed, foot.toe_speed);
    std::printf("\n  %-44s %10s\n", "time per stage", "");
    for (const auto& [stage, s] : times) std::printf("  %-44s %9.2f s\n", stage.c_str(), s);
    std::printf("  %-44s %9.2f s\n", "total", since(start));
}

}  // namespace

void add_demo_command(CLI::App& app) {
    auto a = std::make_shared<DemoArgs>();
    CLI::App* cmd = app.add_subcommand(
        "demo",
        "The whole chain on a built-in walk or a motion file: synthetic stereo video -> capture -> solve\n"
        "-> BVH, GLB, bend-angle CSV, preview MP4 and contact sheet, then the accuracy against the ground\n"
        "truth (the solved paper15 joints against the motion's joints under the markers, whatever its\n"
        "skeleton) and the time per stage.\n"
        "Example: huecap demo -o out/   or   huecap demo --motion take.bvh --seconds 5 -o out/");
    cmd->add_option("-o,--output", a->output, "output folder")->capture_default_str();
    cmd->add_option("--motion", a->motion, "motion to film (builtin:walk, builtin:squat or a .bvh)")->capture_default_str();
    cmd->add_option("--seconds", a->seconds, "length of the take")->capture_default_str();
    cmd->add_option("--noise", a->noise, "sensor noise, 8-bit levels")->capture_default_str();
    cmd->add_option("--lowpass", a->lowpass_hz, "zero-phase Butterworth low pass on the captured markers before the solve, Hz (0: off)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->callback([a] { run(*a); });
}

}  // namespace huecap::cli
