#include "huecap/solve/cluster_offsets_from_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"
#include "huecap/solve/joint_centre_fit.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/rigid_segments.hpp"

namespace huecap {

std::map<std::string, Eigen::Vector3d> cluster_offsets_from_motion(const MarkerSet& set, const Skeleton& skeleton,
                                                                   const MarkerSequence& m) {
    std::map<std::string, Eigen::Vector3d> out;
    std::vector<const JointFormula*> wanted;
    for (const auto& f : set.joints) {
        if (f.cluster.empty() || f.cluster_offset || skeleton.find(f.joint) < 0) continue;
        const auto own = marker_columns(set, m.names, f.all_markers());
        const auto cluster = marker_columns(set, m.names, f.cluster);
        const bool lacks_own = std::find(own.begin(), own.end(), -1) != own.end();
        const bool has_cluster = std::find(cluster.begin(), cluster.end(), -1) == cluster.end();
        if (lacks_own && has_cluster) wanted.push_back(&f);
    }
    if (wanted.empty()) return out;
    // The joints the file defines directly, and the take's rigid segments.
    MarkerBinding direct;
    try {
        direct = bind_marker_set(set, skeleton, m.names);
    } catch (const Error&) {
        return out;  // nothing defined directly: no distance to choose by
    }
    const JointTargets targets = compute_joint_targets(direct, m, skeleton.joint_count());
    const RigidSegments segments = find_rigid_segments(m);
    const auto poses = segment_poses(m, segments);
    const auto rest = skeleton.rest_positions();
    for (const JointFormula* f : wanted) {
        const int joint = skeleton.find(f->joint);
        int anchor = skeleton.joints[joint].parent;
        while (anchor >= 0 && !targets.targeted(anchor)) anchor = skeleton.joints[anchor].parent;
        if (anchor < 0) continue;
        const double expected = (rest[joint] - rest[anchor]).norm();
        const auto cols = marker_columns(set, m.names, f->cluster);
        // The segment holding most of the cluster.
        int home = -1, most = 1;
        for (std::size_t s = 0; s < segments.members.size(); ++s) {
            int in = 0;
            for (int c : cols) in += std::count(segments.members[s].begin(), segments.members[s].end(), c) > 0;
            if (in > most) most = in, home = static_cast<int>(s);
        }
        if (home < 0) continue;
        double best = 1e9;
        JointCentreFit chosen;
        for (std::size_t s = 0; s < segments.members.size(); ++s) {
            if (static_cast<int>(s) == home) continue;
            const JointCentreFit fit = fit_joint_centre(poses[home], poses[s]);
            if (fit.frames < 10 || fit.rms_m > 0.03) continue;
            double sum = 0;
            int n = 0;
            for (int fr = 0; fr < m.frame_count(); ++fr)
                if (pose_valid(poses[home][fr]) && targets.has(fr, anchor))
                    sum += (poses[home][fr] * fit.in_a - targets.at(fr, anchor)).norm(), ++n;
            if (n == 0) continue;
            const double score = std::abs(sum / n - expected) + fit.rms_m;
            if (score < best) best = score, chosen = fit;
        }
        if (!(best < 0.2)) continue;  // no segment turns about a point where the joint should be
        // A hinge (knee, ankle) fixes its axis, not the place along it: there, the joint lies on the
        // limb's line below the anchor, the point of the axis nearest the anchor (the cluster
        // centres that SCoRE leans to are on the skin, to one side), at most 8 cm away.
        if (chosen.hinge_ratio < 0.02 && expected < 0.6) {  // the anchor one bone away
            Eigen::Vector3d anchor_local = Eigen::Vector3d::Zero();
            int n = 0;
            for (int fr = 0; fr < m.frame_count(); ++fr)
                if (pose_valid(poses[home][fr]) && targets.has(fr, anchor))
                    anchor_local += poses[home][fr].inverse() * targets.at(fr, anchor), ++n;
            if (n > 0) {
                anchor_local /= n;
                const Eigen::Vector3d& axis = chosen.axis_in_a;
                chosen.in_a += axis * std::clamp(axis.dot(anchor_local - chosen.in_a), -0.08, 0.08);
            }
        }
        const auto place = place_in_cluster(m, cols, [&](int fr) {
            return pose_valid(poses[home][fr]) ? Eigen::Vector3d(poses[home][fr] * chosen.in_a)
                                               : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        });
        if (place) out[f->joint] = *place;
    }
    return out;
}

}  // namespace huecap
