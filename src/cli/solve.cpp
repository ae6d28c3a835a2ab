// huecap solve MARKERS -o OUT.bvh|.glb|.gltf|.fbx: fits a skeleton to a marker take and writes the
// animation, bend angles and a fit report.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "onto_options.hpp"
#include "rig_character.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/motion_writer.hpp"
#include "huecap/io/read.hpp"
#include "huecap/solve/marker_set_choice.hpp"
#include "huecap/solve/marker_set_writer.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/program_handoff.hpp"
#ifdef HUECAP_WITH_STEREO
#include "huecap/stereo/point_uncertainty.hpp"
#endif

namespace huecap::cli {

namespace {

struct SolveArgs {
    std::string markers;
    std::vector<std::string> outputs;
    std::string marker_set, skeleton, static_trial, angles, report, save_marker_set, rig;
    double pixel_noise = 0.3;
    OntoOptions onto;
    double lowpass_hz = 0;
    double max_gap_seconds = 0.5;
    int threads = 0;
    bool keep_lengths = false;
    bool per_frame = false;
    bool quiet = false;
};

void run(const SolveArgs& a) {
#ifndef HUECAP_WITH_STEREO
    // Reading a rig needs OpenCV, which the light front does not load: huecap-import carries it.
    if (!a.rig.empty()) throw ProgramHandoff("huecap-import", "weighing markers by the rig's covariance (--rig)");
#endif
    for (const auto& out : a.outputs) {
        check_motion_path(out);
    }
    const MarkerSequence markers = read_markers(a.markers);
    if (markers.frame_count() == 0 || markers.marker_count() == 0)
        throw Error(a.markers + ": no usable frames (the file holds no marker samples)");

    MarkerSet set;
    SkeletonTemplate skeleton;
    std::string set_name = a.marker_set;
    std::string choice = set_name.empty() ? "" : "given";
    bool automatic = false, save_inferred = false;
    if (set_name.empty() && a.skeleton.empty()) {
        AutomaticMarkerSet chosen;
        try {
            chosen = choose_or_infer_marker_set(markers);
        } catch (const Error& e) {
            throw Error(a.markers + ": " + e.what() + "; give --markerset FILE.json or --skeleton FILE.bvh (markers named after its joints)");
        }
        automatic = true;
        set = chosen.set;
        skeleton = chosen.skeleton;
        choice = chosen.choice;
        if (!a.quiet && chosen.fit) std::printf("marker set: %s (detected; %s)\n", set.name.c_str(), choice.c_str());
        if (!a.quiet && chosen.inferred) std::printf("no shipped marker set fits: skeleton %s\n", choice.c_str());
        save_inferred = chosen.inferred.has_value() && !a.save_marker_set.empty();
    }
    if (!set_name.empty()) {
        set = find_marker_set(set_name);
        const std::string sk = a.skeleton.empty() ? set.default_skeleton : a.skeleton;
        if (sk.empty()) throw Error("marker set " + set.name + " names no skeleton: give --skeleton");
        skeleton = find_skeleton_template(sk);
    } else if (!automatic) {
        skeleton = find_skeleton_template(a.skeleton);
        set = marker_set_from_joint_names(skeleton.skeleton, markers.names);
        if (!a.quiet)
            std::printf("markers matched to %zu of %d joints of %s by name\n", set.joints.size(),
                        skeleton.skeleton.joint_count(), skeleton.name.c_str());
    }
    MarkerSequence static_markers;
    if (!a.static_trial.empty()) static_markers = read_markers(a.static_trial);

    SolveOptions options;
    options.lowpass_hz = a.lowpass_hz;
    options.max_gap_seconds = a.max_gap_seconds;
    options.threads = a.threads;
    options.calibrate = !a.keep_lengths;
    options.temporal.enabled = !a.per_frame;
#ifdef HUECAP_WITH_STEREO
    if (!a.rig.empty()) options.stereo = stereo_uncertainty(load_rig(a.rig), a.pixel_noise);
#endif
    SolveResult result = solve_markers(markers, set, skeleton, options, a.static_trial.empty() ? nullptr : &static_markers);
    result.report.markers_file = a.markers;
    result.report.marker_set_choice = choice.empty() ? "joint names" : choice;
    for (const auto& w : result.report.warnings) std::fprintf(stderr, "huecap: warning: %s\n", w.c_str());

    const Clip animation = apply_onto(result.clip, a.onto, a.quiet);
    const auto character = rig_character_mesh(a.onto.rig);  // the --onto rig's own mesh, if it has one
    MotionWriteOptions write;
    write.character = character ? &*character : nullptr;
    for (const auto& out : a.outputs) {
        write_motion(animation, out, write);
        if (!a.quiet) std::printf("wrote %s\n", out.c_str());
    }
    if (save_inferred) {  // after the solve: a take that fails to solve leaves no set behind
        write_marker_set_files(set, skeleton, a.save_marker_set);
        if (!a.quiet) std::printf("wrote %s (and its .skeleton.json)\n", a.save_marker_set.c_str());
    }
    if (!a.angles.empty()) {
        write_bend_angles_csv(result.angles, result.clip.rate, result.clip.first_frame, a.angles);
        if (!a.quiet) std::printf("wrote %s (%zu bend angles)\n", a.angles.c_str(), result.angles.names.size());
    }
    if (!a.report.empty()) {
        write_fit_report(result.report, a.report);
        if (!a.quiet) std::printf("wrote %s\n", a.report.c_str());
    }
    if (!a.quiet) std::printf("%s", fit_report_summary(result.report).c_str());
}

}  // namespace

void add_solve_command(CLI::App& app) {
    auto args = std::make_shared<SolveArgs>();
    CLI::App* cmd = app.add_subcommand(
        "solve",
        "Fit a skeleton to a marker take (C3D, TRC, CSV) and write its animation.\n"
        "Joint centres come from the marker set (skeletons/*.json: paper15, cmu41, plugin-gait,\n"
        "helen-hayes, isb-qualisys, optitrack-skeleton, optitrack-baseline, keypoints,\n"
        "opensim-gait2392, or your own; chosen by the file's marker names when not given, or a\n"
        "skeleton inferred from the markers' motion when none fits); bone lengths are calibrated\n"
        "from the take (or --calibrate);\n"
        "each frame is solved by inverse kinematics, then the take is smoothed in time. Writes BVH / glTF /\n"
        "GLB / FBX, bend angles as CSV\n"
        "and a fit report (residuals per marker, gaps, bone lengths).");
    cmd->add_option("markers", args->markers, "Marker file: .c3d, .trc or .csv")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", args->outputs, "Output animation: .bvh, .glb, .gltf or .fbx (several allowed)")->required();
    cmd->add_option("--markerset", args->marker_set,
                    "Marker set name (skeletons/NAME.json) or file; detected from the marker names when omitted");
    cmd->add_option("--skeleton", args->skeleton,
                    "Skeleton template name (skeletons/NAME.skeleton.json), file, or a .bvh whose joints the "
                    "markers are named after (then no --markerset is needed)");
    cmd->add_option("--calibrate", args->static_trial, "Static trial: bone lengths from it, and where joints that follow a marker cluster sit (opensim-gait2392 knees, ankles)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--save-markerset", args->save_marker_set,
                    "When no shipped set fits and the skeleton is inferred from the markers' motion: write the "
                    "inferred marker set here (and its skeleton beside it as NAME.skeleton.json) to edit and reuse");
    cmd->add_flag("--keep-lengths", args->keep_lengths, "Keep the template's bone lengths (no calibration)");
    cmd->add_option("--rig", args->rig,
                    "The stereo rig (rig.json) a huecap capture came from: each marker is weighed by its "
                    "covariance, far less sure along its depth than across it (without: isotropic)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--pixel-noise", args->pixel_noise, "With --rig: the centroid noise per view, pixels")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--per-frame", args->per_frame,
                  "Per-frame IK only: no temporal solve (by default the poses are smoothed over the take, "
                  "as strongly as the markers' noise asks)");
    cmd->add_option("--angles", args->angles, "Write bend angles (degrees) and root position per frame as CSV");
    cmd->add_option("--report", args->report, "Write the fit report as JSON");
    cmd->add_option("--lowpass", args->lowpass_hz, "Zero-phase Butterworth low-pass cutoff on the markers, Hz (0: off)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-gap", args->max_gap_seconds, "Longest marker gap to interpolate, seconds")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--threads", args->threads, "Solver threads (0: all)")->capture_default_str()->check(CLI::NonNegativeNumber);
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    add_onto_options(*cmd, args->onto);
    cmd->callback([args] { run(*args); });
}

}  // namespace huecap::cli
