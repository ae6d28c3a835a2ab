#include "huecap/synth/accuracy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"
#include "huecap/stereo/triangulate.hpp"
#include "huecap/solve/bend_angles.hpp"
#include "huecap/solve/foot_contacts.hpp"
#include "huecap/solve/motion_quality.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap::synth {

MarkerAccuracy compare_markers(const MarkerSequence& captured, const MarkerSequence& truth) {
    MarkerAccuracy a;
    std::vector<int> column(truth.marker_count(), -1);
    bool any = false;
    for (int m = 0; m < truth.marker_count(); ++m) {
        column[m] = captured.find(truth.names[m]);
        any = any || column[m] >= 0;
    }
    if (!any) throw Error("accuracy: the capture names none of the truth markers");
    const int frames = std::min(captured.frame_count(), truth.frame_count());
    std::vector<double> sum(truth.marker_count(), 0.0);
    std::vector<long> count(truth.marker_count(), 0);
    double total = 0.0;
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < truth.marker_count(); ++m) {
            if (truth.is_missing(f, m)) continue;
            ++a.truth_samples;
            if (column[m] < 0 || captured.is_missing(f, column[m])) continue;
            const Eigen::Vector3f c = captured.at(f, column[m]);
            const double e = (c - truth.at(f, m)).cast<double>().norm();
            total += e * e;
            sum[m] += e * e;
            ++count[m];
            ++a.samples;
            a.max_mm = std::max(a.max_mm, 1000 * e);
            a.mislabelled += nearer_another_marker(truth, f, m, c);
        }
    a.rms_mm = a.samples ? 1000 * std::sqrt(total / a.samples) : std::numeric_limits<double>::quiet_NaN();
    for (int m = 0; m < truth.marker_count(); ++m)
        a.rms_mm_per_marker.push_back(count[m] ? 1000 * std::sqrt(sum[m] / count[m]) : std::numeric_limits<double>::quiet_NaN());
    return a;
}

MotionAccuracy compare_motions(const Clip& solved, const Clip& truth, const std::vector<std::string>& joints) {
    MotionAccuracy a;
    std::vector<std::pair<int, int>> pairs;
    for (int j = 0; j < truth.joint_count(); ++j) {
        const std::string& name = truth.skeleton.joints[j].name;
        if (!joints.empty() && std::find(joints.begin(), joints.end(), name) == joints.end()) continue;
        const int s = solved.skeleton.find(name);
        if (s >= 0) pairs.emplace_back(s, j);
    }
    if (pairs.empty()) throw Error("accuracy: the solved and true skeletons share no joint names");
    a.frames = std::min(solved.frame_count(), truth.frame_count());
    double sum = 0;
    long n = 0;
    for (int f = 0; f < a.frames; ++f) {
        const auto ps = world_positions(solved, f), pt = world_positions(truth, f);
        for (auto [s, t] : pairs) {
            sum += (ps[s] - pt[t]).squaredNorm();
            ++n;
        }
    }
    a.joint_rms_mm = n ? 1000 * std::sqrt(sum / n) : 0.0;
    const BendAngles as = compute_bend_angles(solved, template_from_skeleton(solved.skeleton, "solved").roles);
    const BendAngles at = compute_bend_angles(truth, template_from_skeleton(truth.skeleton, "truth").roles);
    auto rms = [&](const char* l, const char* r) {
        double s2 = 0;
        long k = 0;
        for (const char* name : {l, r}) {
            const int i = as.find(name), j = at.find(name);
            if (i < 0 || j < 0) continue;
            for (int f = 0; f < a.frames; ++f) {
                const double d = as.at(f, i) - at.at(f, j);
                if (std::isfinite(d)) {
                    s2 += d * d;
                    ++k;
                }
            }
        }
        return k ? std::sqrt(s2 / k) : std::numeric_limits<double>::quiet_NaN();
    };
    a.knee_rms_deg = rms("l_knee_flexion", "r_knee_flexion");
    a.elbow_rms_deg = rms("l_elbow_flexion", "r_elbow_flexion");
    return a;
}

int JointTracks::find(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

JointTracks joint_tracks(const Clip& clip, const std::vector<std::string>& names) {
    const SkeletonTemplate roles = template_from_skeleton(clip.skeleton, "clip");
    JointTracks t;
    std::vector<int> joints;
    for (const std::string& name : names) {
        int joint = -1;
        for (int r = 0; r < kRoleCount && joint < 0; ++r)
            if (name == role_name(static_cast<Role>(r))) joint = roles.roles[r];
        if (joint < 0) joint = clip.skeleton.find(name);
        if (joint < 0) continue;
        t.names.push_back(name);
        joints.push_back(joint);
    }
    t.frames = clip.frame_count();
    t.positions.reserve(static_cast<std::size_t>(t.frames) * names.size());
    for (int f = 0; f < t.frames; ++f) {
        const auto p = world_positions(clip, f);
        for (int j : joints) t.positions.push_back(p[static_cast<std::size_t>(j)]);
    }
    return t;
}

JointTracks truth_joint_tracks(const SynthPlan& plan) {
    JointTracks t;
    t.names = plan.truth.names;
    t.frames = static_cast<int>(plan.source_frames.size());
    t.positions.reserve(static_cast<std::size_t>(t.frames) * t.names.size());
    for (int source : plan.source_frames) {
        const auto p = world_positions(plan.motion, source);
        for (int j : plan.marker_joint) t.positions.push_back(p[static_cast<std::size_t>(j)]);
    }
    return t;
}

namespace {

// Degrees between the segment into the middle joint and the one out of it (0 = straight).
double flexion_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d u = b - a, v = c - b;
    return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
}

}  // namespace

MotionAccuracy compare_joint_tracks(const JointTracks& solved, const JointTracks& truth) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    MotionAccuracy a;
    a.frames = std::min(solved.frames, truth.frames);
    std::vector<std::pair<int, int>> pairs;  // (solved, truth)
    for (int j = 0; j < static_cast<int>(truth.names.size()); ++j) {
        const int s = solved.find(truth.names[static_cast<std::size_t>(j)]);
        if (s >= 0) pairs.emplace_back(s, j);
    }
    if (pairs.empty()) throw Error("accuracy: the solve has none of the truth's joints");
    double total = 0;
    long count = 0;
    for (auto [s, t] : pairs) {
        double sum = 0;
        long n = 0;
        for (int f = 0; f < a.frames; ++f) {
            const double e2 = (solved.at(f, s) - truth.at(f, t)).squaredNorm();
            if (!std::isfinite(e2)) continue;
            sum += e2;
            ++n;
        }
        a.joint_names.push_back(truth.names[static_cast<std::size_t>(t)]);
        a.rms_mm_per_joint.push_back(n ? 1000 * std::sqrt(sum / n) : nan);
        total += sum;
        count += n;
    }
    a.joint_rms_mm = count ? 1000 * std::sqrt(total / count) : nan;

    // RMS over both sides and all frames of the flexion error at `middle`.
    auto flexion_rms = [&](Role l_upper, Role l_middle, Role l_lower, Role r_upper, Role r_middle, Role r_lower) {
        double sum = 0;
        long n = 0;
        for (const auto& side : {std::array<Role, 3>{l_upper, l_middle, l_lower}, std::array<Role, 3>{r_upper, r_middle, r_lower}}) {
            std::array<int, 3> s{}, t{};
            bool have = true;
            for (std::size_t k = 0; k < 3; ++k) {
                s[k] = solved.find(role_name(side[k]));
                t[k] = truth.find(role_name(side[k]));
                have = have && s[k] >= 0 && t[k] >= 0;
            }
            if (!have) continue;
            for (int f = 0; f < a.frames; ++f) {
                const double d = flexion_deg(solved.at(f, s[0]), solved.at(f, s[1]), solved.at(f, s[2])) -
                                 flexion_deg(truth.at(f, t[0]), truth.at(f, t[1]), truth.at(f, t[2]));
                if (!std::isfinite(d)) continue;
                sum += d * d;
                ++n;
            }
        }
        return n ? std::sqrt(sum / n) : nan;
    };
    a.knee_rms_deg = flexion_rms(Role::LeftHip, Role::LeftKnee, Role::LeftAnkle, Role::RightHip, Role::RightKnee, Role::RightAnkle);
    a.elbow_rms_deg = flexion_rms(Role::LeftShoulder, Role::LeftElbow, Role::LeftWrist, Role::RightShoulder,
                                  Role::RightElbow, Role::RightWrist);
    return a;
}

MotionAccuracy compare_with_synth_truth(const Clip& solved, const SynthPlan& plan) {
    const JointTracks truth = truth_joint_tracks(plan);
    return compare_joint_tracks(joint_tracks(solved, truth.names), truth);
}

std::vector<FootAccuracy> compare_feet(const Clip& solved, const Clip& truth, double stance_speed) {
    // The true stance: the truth's own feet through the contact detector's speed rule alone.
    ContactOptions rule;
    rule.max_speed = stance_speed;
    rule.max_height = std::numeric_limits<double>::infinity();
    rule.min_frames = 1;
    rule.plant_radius = 0.0;
    const FootContacts true_stance = detect_foot_contacts(truth, template_from_skeleton(truth.skeleton, "truth"), rule);
    // The same frames on the solved skeleton's ankles and toes.
    const SkeletonTemplate s = template_from_skeleton(solved.skeleton, "solved");
    FootContacts solved_stance = true_stance;
    for (std::size_t k = 0; k < true_stance.feet.size(); ++k) {
        const bool left = true_stance.feet[k] == "left";
        solved_stance.ankle[k] = s.role(left ? Role::LeftAnkle : Role::RightAnkle);
        solved_stance.toe[k] = s.role(left ? Role::LeftToe : Role::RightToe);
    }
    const std::vector<FootSlide> t = foot_slide(truth, true_stance);
    std::vector<FootAccuracy> out;
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (solved_stance.ankle[k] < 0) continue;
        FootAccuracy a;
        a.foot = t[k].foot;
        a.stance_frames = t[k].stance_frames;
        a.true_ankle_speed = t[k].ankle_speed;
        a.true_toe_speed = t[k].toe_speed;
        out.push_back(a);
    }
    FootContacts only_solved = solved_stance;  // feet the solved skeleton has
    only_solved.feet.clear(), only_solved.ankle.clear(), only_solved.toe.clear();
    std::vector<std::uint8_t> stance;
    for (std::size_t k = 0; k < solved_stance.feet.size(); ++k) {
        if (solved_stance.ankle[k] < 0) continue;
        only_solved.feet.push_back(solved_stance.feet[k]);
        only_solved.ankle.push_back(solved_stance.ankle[k]);
        only_solved.toe.push_back(solved_stance.toe[k]);
    }
    for (int f = 0; f < solved_stance.frames; ++f)
        for (std::size_t k = 0; k < solved_stance.feet.size(); ++k)
            if (solved_stance.ankle[k] >= 0) stance.push_back(solved_stance.in_stance(f, static_cast<int>(k)));
    only_solved.stance = stance;
    const std::vector<FootSlide> sv = foot_slide(solved, only_solved);
    for (std::size_t k = 0; k < out.size(); ++k) {
        out[k].solved_ankle_speed = sv[k].ankle_speed;
        out[k].solved_toe_speed = std::isfinite(out[k].true_toe_speed) ? sv[k].toe_speed : std::numeric_limits<double>::quiet_NaN();
    }
    return out;
}

FloorAccuracy lowest_joint(const Clip& solved) {
    FloorAccuracy low;
    low.lowest_m = std::numeric_limits<double>::infinity();
    for (int f = 0; f < solved.frame_count(); ++f) {
        const auto p = world_positions(solved, f);
        for (int j = 0; j < solved.joint_count(); ++j)
            if (p[j].y() < low.lowest_m) low = {solved.skeleton.joints[j].name, f, p[j].y()};
    }
    return low;
}

ChainAccuracy judge_synth_take(const SynthPlan& plan, const TakeVisibility& seen, const MarkerSequence& captured,
                               const Clip& solved, double visible_fraction) {
    ChainAccuracy out;
    out.markers = compare_markers(captured, plan.truth);
    out.motion = compare_with_synth_truth(solved, plan);
    out.visible = count_visible(captured, plan.truth, seen, visible_fraction);
    out.depth_m = mean_marker_depth_m(plan);
    out.depth_resolution_m = depth_resolution(plan.rig, out.depth_m);
    out.feet = compare_feet(solved, truth_clip(plan));
    out.floor = lowest_joint(solved);
    return out;
}

}  // namespace huecap::synth
