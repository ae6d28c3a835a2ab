// huecap demo: the whole chain on a built-in walk (or any motion file), with its accuracy against
// the ground truth.
//   synth (paper rig, actor 4-8 m) -> capture (detect, link, triangulate, track) -> solve
//   -> BVH, GLB, bend-angle CSV -> preview MP4 and contact sheet -> accuracy table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "huecap/synth/demo.hpp"

namespace huecap::cli {

namespace {

void print_report(const synth::DemoOptions& o, const synth::DemoResult& r, const std::string& folder, double total_s) {
    const synth::ChainAccuracy& acc = r.accuracy;
    const synth::MotionAccuracy& mo = acc.motion;
    std::size_t worst = 0;
    for (std::size_t j = 1; j < mo.rms_mm_per_joint.size(); ++j)
        if (!(mo.rms_mm_per_joint[j] <= mo.rms_mm_per_joint[worst])) worst = j;
    const double dz_mm = 1000 * acc.depth_resolution_m;
    std::printf("\nhuecap demo: %s, %d frames at %.0f fps, paper rig (640x480, f 8 mm, b 240 mm)\n", o.motion.c_str(),
                r.frames, r.rate);
    std::printf("  outputs in %s: take/ (left.mp4, right.mp4, rig.json, truth, markers.trc), %s.bvh, %s.glb,\n"
                "  bend_angles.csv, contacts.csv, preview.mp4, contact_sheet.png\n\n", folder.c_str(), r.name.c_str(), r.name.c_str());
    std::printf("  %-44s %10s\n", "accuracy against the ground truth", "");
    std::printf("  %-44s %10.2f m\n", "mean actor depth", acc.depth_m);
    std::printf("  %-44s %10.1f mm\n", "depth resolution at that depth (eq. 11)", dz_mm);
    std::printf("  %-44s %10.1f mm\n", "3-D marker RMS error", acc.markers.rms_mm);
    std::printf("  %-44s %10.1f mm\n", "3-D marker max error", acc.markers.max_mm);
    std::printf("  %-44s %10.2f\n", "marker RMS / depth resolution", acc.markers.rms_mm / dz_mm);
    std::printf("  %-44s %9.1f %%\n", "visible markers captured (seen by both)", 100.0 * acc.visible.found_fraction());
    std::printf("  %-44s %10ld of %ld\n", "mislabelled marker samples", acc.markers.mislabelled, acc.markers.samples);
    std::printf("  %-44s %10.1f mm\n", "joint position RMS error (solved skeleton)", mo.joint_rms_mm);
    std::printf("  %-44s %10.1f mm\n", ("worst joint (" + mo.joint_names[worst] + ")").c_str(), mo.rms_mm_per_joint[worst]);
    std::printf("  %-44s %10.2f deg\n", "knee flexion RMS error", mo.knee_rms_deg);
    std::printf("  %-44s %10.2f deg\n", "elbow flexion RMS error", mo.elbow_rms_deg);
    const auto jitter = std::max_element(r.report.jitter.begin(), r.report.jitter.end(),
                                         [](const JointJitter& x, const JointJitter& y) { return x.rms_acceleration < y.rms_acceleration; });
    if (jitter != r.report.jitter.end())
        std::printf("  %-44s %8.2f m/s^2\n", ("highest jitter, RMS acceleration (" + jitter->joint + ")").c_str(), jitter->rms_acceleration);
    for (const auto& foot : r.report.feet)
        std::printf("  %-44s %6.3f / %.3f m/s\n", (foot.foot + " foot slide in stance, ankle / toe (" + std::to_string(foot.stance_frames) + " frames)").c_str(),
                    foot.ankle_speed, foot.toe_speed);
    for (const auto& foot : acc.feet)
        std::printf("  %-44s %6.3f / %.3f m/s (truth %.3f / %.3f)\n",
                    (foot.foot + " foot in true stance, ankle / toe (" + std::to_string(foot.stance_frames) + " frames)").c_str(),
                    foot.solved_ankle_speed, foot.solved_toe_speed, foot.true_ankle_speed, foot.true_toe_speed);
    std::printf("  %-44s %8.1f mm\n", ("lowest joint above the floor (" + acc.floor.joint + ")").c_str(), 1000 * acc.floor.lowest_m);
    std::printf("\n  %-44s %10s\n", "time per stage", "");
    for (const auto& [stage, s] : r.stage_seconds) std::printf("  %-44s %9.2f s\n", stage.c_str(), s);
    std::printf("  %-44s %9.2f s\n", "total", total_s);
}

}  // namespace

void add_demo_command(CLI::App& app) {
    struct DemoArgs {
        std::string output = "out";
        synth::DemoOptions demo;
    };
    auto a = std::make_shared<DemoArgs>();
    CLI::App* cmd = app.add_subcommand(
        "demo",
        "The whole chain on a built-in walk or a motion file: synthetic stereo video -> capture -> solve\n"
        "-> BVH, GLB, bend-angle CSV, preview MP4 and contact sheet, then the accuracy against the ground\n"
        "truth (the solved paper15 joints against the motion's joints under the markers, whatever its\n"
        "skeleton) and the time per stage.\n"
        "Example: huecap demo -o out/   or   huecap demo --motion take.bvh --seconds 5 -o out/");
    cmd->add_option("-o,--output", a->output, "output folder")->capture_default_str();
    cmd->add_option("--motion", a->demo.motion, "motion to film (builtin:walk, builtin:squat or a .bvh)")->capture_default_str();
    cmd->add_option("--seconds", a->demo.seconds, "length of the take")->capture_default_str();
    cmd->add_option("--noise", a->demo.noise, "sensor noise, 8-bit levels")->capture_default_str();
    cmd->add_option("--lowpass", a->demo.lowpass_hz, "zero-phase Butterworth low pass on the captured markers before the solve, Hz (0: off)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->callback([a] {
        const auto start = std::chrono::steady_clock::now();
        std::string stage_shown;
        const synth::DemoResult r = synth::run_demo(a->demo, a->output, [&](const std::string& stage, int done, int total) {
            if (!stage_shown.empty() && stage != stage_shown) std::fprintf(stderr, "\n");
            stage_shown = stage;
            std::fprintf(stderr, "\rdemo: %s %d/%d frames", stage.c_str(), done, total);
        });
        std::fprintf(stderr, "\n");
        print_report(a->demo, r, a->output, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    });
}

}  // namespace huecap::cli
