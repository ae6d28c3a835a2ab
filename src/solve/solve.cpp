#include "huecap/solve/solve.hpp"

#include <chrono>
#include <cmath>

#include "huecap/error.hpp"
#include "huecap/solve/butterworth.hpp"
#include "huecap/solve/calibration.hpp"
#include "huecap/solve/cluster_offsets_from_motion.hpp"
#include "huecap/solve/motion_quality.hpp"
#include "huecap/solve/posed_joints.hpp"
#include "huecap/solve/reroot.hpp"
#include "huecap/solve/segment_shapes.hpp"

namespace huecap {

static JointTargets targets_for(const MarkerSequence& markers, const MarkerSet& set, const Skeleton& skeleton,
                                MarkerBinding* binding_out, const std::map<std::string, Eigen::Vector3d>& clusters = {}) {
    MarkerBinding binding = bind_marker_set(set, skeleton, markers.names, clusters);
    JointTargets t = compute_joint_targets(binding, markers, skeleton.joint_count());
    if (binding_out) *binding_out = std::move(binding);
    return t;
}

// One warning per marker that took unlabelled tracks back: how many, over which frames.
static void report_adopted_tracks(const std::vector<AdoptedTrack>& adopted, int first_frame, FitReport& report) {
    for (std::size_t i = 0; i < adopted.size();) {
        std::size_t e = i;
        int samples = 0;
        while (e < adopted.size() && adopted[e].marker == adopted[i].marker) samples += adopted[e].last - adopted[e].first + 1, ++e;
        report.warnings.push_back(adopted[i].marker + ": " + std::to_string(e - i) + " unlabelled track runs (" +
                                  std::to_string(samples) + " samples, frames " + std::to_string(first_frame + adopted[i].first) + "-" +
                                  std::to_string(first_frame + adopted[e - 1].last) + ") taken back: missing there, they keep its distances to the body");
        i = e;
    }
}

SolveResult solve_markers(const MarkerSequence& input, const MarkerSet& set, const SkeletonTemplate& skeleton,
                          const SolveOptions& options, const MarkerSequence* static_trial) {
    // A rig moved by a joint below a still root is solved from that joint (solve/reroot.hpp).
    if (const int free_joint = free_joint_below_root(skeleton.skeleton); free_joint > 0)
        return solve_rerooted(input, set, skeleton, free_joint, options, static_trial);
    const auto started = std::chrono::steady_clock::now();
    if (input.frame_count() == 0) throw Error("the take has no frames");
    MarkerSequence markers = input;
    SolveResult out;
    report_adopted_tracks(adopt_unlabelled_tracks(markers, options.unlabelled), markers.first_frame, out.report);
    if (options.lowpass_hz > 0) lowpass_markers(markers, options.lowpass_hz);

    MarkerBinding binding;
    std::map<std::string, Eigen::Vector3d> clusters;
    if (static_trial) {
        clusters = learn_cluster_offsets(set, skeleton.skeleton, *static_trial);
    } else {
        clusters = cluster_offsets_from_motion(set, skeleton.skeleton, markers);
        for (const auto& [joint, local] : clusters)
            out.report.warnings.push_back(joint + ": its markers are absent and no static trial was given (--calibrate); "
                                          "placed in its cluster at the centre of rotation the take's motion shows");
    }
    out.targets = targets_for(markers, set, skeleton.skeleton, &binding, clusters);
    JointTargets& targets = out.targets;
    std::vector<char> measured(targets.positions.size());
    int usable = 0;
    for (int f = 0; f < targets.frames; ++f) {
        bool any = false;
        for (int j = 0; j < targets.joints; ++j) {
            const bool m = targets.targeted(j) && targets.has(f, j);
            measured[static_cast<std::size_t>(f) * targets.joints + j] = m;
            any = any || m;
        }
        usable += any;
    }
    // A joint whose formula gives a position in no frame at all (its markers are always missing
    // or the frame they span is degenerate) has no target: its neighbours and the template place it.
    std::vector<std::pair<std::string, std::string>> undefined = binding.undefined_joints;
    for (const auto& term : binding.terms) {
        bool seen = false;
        for (int f = 0; f < targets.frames && !seen; ++f) seen = targets.has(f, term.joint);
        if (seen) continue;
        undefined.emplace_back(term.formula->joint, "no frame gives it a position from " + targets.sources[term.joint] +
                                                        " (missing in every frame, or the frame they span is degenerate)");
        targets.weights[term.joint] = 0.0;
        targets.sources[term.joint].clear();
    }
    if (usable == 0) {
        std::string need;
        for (const auto& term : binding.terms) need += (need.empty() ? "" : "; ") + term.formula->joint;
        throw Error("no usable frames: in every frame the markers of every joint (" + need + ") are missing");
    }
    const int max_gap = options.max_gap_frames >= 0
                            ? options.max_gap_frames
                            : static_cast<int>(std::lround(options.max_gap_seconds * (markers.rate > 0 ? markers.rate : 0)));
    const std::vector<TargetGap> gaps = fill_target_gaps(targets, max_gap);
    if (options.stereo) weigh_by_stereo_uncertainty(targets, *options.stereo);

    // Bone lengths: from the static trial, or from the take itself.
    out.skeleton = skeleton;
    if (options.calibrate) {
        JointTargets static_targets;
        if (static_trial) {
            MarkerSequence st = *static_trial;
            if (options.lowpass_hz > 0 && st.rate > 2.5 * options.lowpass_hz) lowpass_markers(st, options.lowpass_hz);
            static_targets = targets_for(st, set, skeleton.skeleton, nullptr, clusters);
            fill_target_gaps(static_targets, max_gap);
        }
        const JointTargets& calibration_targets = static_trial ? static_targets : targets;
        Skeleton& calibrated = out.skeleton.skeleton;
        if (measurable_bones(skeleton.skeleton, calibration_targets)) {
            calibrated = calibrate_bone_lengths(skeleton.skeleton, calibration_targets).skeleton;
            if (options.fit_segment_shapes) fit_segment_shapes(calibrated, calibration_targets);
        } else {
            out.report.warnings.push_back("no frame sees both ends of any bone: the template's bone lengths are kept");
        }
        // Bones from joints without targets: measured on a first solve.
        Clip first;
        first.skeleton = calibrated;
        first.resize(calibration_targets.frames);
        solve_frames(calibration_targets, skeleton.hinges, options.ik, options.threads, first);
        refine_bone_lengths(calibrated, calibration_targets, first);
    }
    Clip& clip = out.clip;
    clip.skeleton = out.skeleton.skeleton;
    clip.rate = markers.rate;
    clip.first_frame = markers.first_frame;
    clip.resize(targets.frames);
    std::vector<Eigen::Matrix3d> information;
    const std::vector<FrameFit> fits = solve_frames(targets, out.skeleton.hinges, options.ik, options.threads, clip,
                                                    options.progress, options.temporal.enabled ? &information : nullptr);
    const double noise_m = options.temporal.noise_m > 0 ? options.temporal.noise_m
                           : targets.noise_m > 0        ? targets.noise_m
                                                        : estimate_target_noise(targets);
    JointTargets smoothed;  // what the last solve fitted
    if (options.temporal.enabled && noise_m > 0)
        temporal_solve(targets, out.skeleton.hinges, options.ik, options.threads, noise_m, options.temporal, clip, information,
                       &smoothed);
    else
        smoothed = targets;
    const int hidden_hinge_samples = options.temporal.enabled && noise_m > 0
                                         ? place_hidden_hinges(smoothed, clip, out.skeleton.hinges, options.hidden_hinges)
                                         : 0;
    const ContactOptions::Mode contacts = options.contacts.mode;
    if (contacts == ContactOptions::Mode::on || (contacts == ContactOptions::Mode::automatic && input.source_format == "capture")) {
        out.contacts = detect_foot_contacts(clip, out.skeleton, options.contacts);
        // On the smoothed targets and without smoothing the joints again: smoothing each joint on
        // its own would undo the exact balance of leg angles that holds a planted ankle still.
        plant_feet(smoothed, out.contacts, clip, out.skeleton, options.contacts);
        solve_frames(smoothed, out.skeleton.hinges, options.ik, options.threads, clip, {}, nullptr, true);
    } else if (hidden_hinge_samples > 0) {
        solve_frames(smoothed, out.skeleton.hinges, options.ik, options.threads, clip, {}, nullptr, true);
    }

    // Report.
    FitReport& r = out.report;
    r.marker_set = set.name;
    r.skeleton = skeleton.name;
    r.frames = targets.frames;
    r.joints = clip.joint_count();
    r.lowpass_hz = options.lowpass_hz;
    r.max_gap_frames = max_gap;
    r.temporal = options.temporal.enabled && noise_m > 0;
    r.noise_mm = 1000 * noise_m;
    r.hidden_limb_samples = hidden_hinge_samples;
    std::vector<double> sum(r.joints, 0.0), peak(r.joints, 0.0);
    std::vector<int> seen(r.joints, 0);
    double total = 0, total_sq = 0;
    long count = 0;
    for (int f = 0; f < targets.frames; ++f) {
        if (fits[f].targets == 0) {
            r.unsolved_frames.push_back(targets.first_frame + f);
            continue;
        }
        ++r.solved_frames;
        const auto p = world_positions(clip, f);
        for (int j = 0; j < r.joints; ++j) {
            if (!measured[static_cast<std::size_t>(f) * targets.joints + j]) continue;
            const double d = (p[j] - targets.at(f, j)).norm() * 1000.0;
            sum[j] += d, peak[j] = std::max(peak[j], d), ++seen[j];
            total += d, total_sq += d * d, ++count;
            r.max_residual_mm = std::max(r.max_residual_mm, d);
        }
    }
    r.mean_residual_mm = count ? total / count : 0.0;
    r.rms_residual_mm = count ? std::sqrt(total_sq / count) : 0.0;
    for (int j = 0; j < r.joints; ++j) {
        if (!targets.targeted(j)) continue;
        r.per_target.push_back({clip.skeleton.joints[j].name, targets.sources[j], seen[j],
                                seen[j] ? sum[j] / seen[j] : 0.0, peak[j]});
    }
    for (const auto& g : gaps)
        r.gaps.push_back({clip.skeleton.joints[g.joint].name, targets.first_frame + g.first,
                          targets.first_frame + g.last, g.filled});
    for (int j = 1; j < r.joints; ++j)
        r.bone_lengths_m.emplace_back(clip.skeleton.joints[j].name, clip.skeleton.joints[j].offset.norm());
    r.unused_markers = binding.unused_markers;
    r.skipped_joints = binding.skipped_joints;
    r.name_mapping = binding.name_mapping;
    report_posed_joints(clip.skeleton, targets, undefined, set.name, r);
    out.angles = compute_bend_angles(clip, out.skeleton.roles);
    r.jitter = joint_jitter(clip);
    r.feet = foot_slide(clip, out.contacts);
    r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return out;
}

}  // namespace huecap
