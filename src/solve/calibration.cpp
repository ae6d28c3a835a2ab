#include "huecap/solve/calibration.hpp"

#include <algorithm>

#include "huecap/error.hpp"

namespace huecap {

static double median(std::vector<double> v) {
    const auto mid = v.begin() + v.size() / 2;
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// A bone is measurable when some frame sees targets at both of its ends (or at the nearest
// targeted joints above and below it).
bool measurable_bones(const Skeleton& skeleton, const JointTargets& targets) {
    for (int j = 1; j < skeleton.joint_count(); ++j) {
        if (!targets.targeted(j)) continue;
        int a = skeleton.joints[j].parent;
        while (a >= 0 && !targets.targeted(a)) a = skeleton.joints[a].parent;
        if (a < 0) continue;
        for (int f = 0; f < targets.frames; ++f)
            if (targets.has(f, j) && targets.has(f, a)) return true;
    }
    return false;
}

BoneCalibration calibrate_bone_lengths(const Skeleton& skeleton, const JointTargets& targets) {
    const int n = skeleton.joint_count();
    const auto rest = skeleton.rest_positions();
    std::vector<std::vector<double>> factors(n);
    std::vector<double> all;
    BoneCalibration c;
    c.samples.assign(n, 0);
    std::vector<double> lengths;
    for (int j = 1; j < n; ++j) {
        if (!targets.targeted(j)) continue;
        int a = skeleton.joints[j].parent;
        while (a >= 0 && !targets.targeted(a)) a = skeleton.joints[a].parent;
        if (a < 0) continue;
        const double rest_distance = (rest[j] - rest[a]).norm();
        if (rest_distance < 1e-9) continue;  // coincident joints: nothing to measure
        lengths.clear();
        for (int f = 0; f < targets.frames; ++f)
            if (targets.has(f, j) && targets.has(f, a)) lengths.push_back((targets.at(f, j) - targets.at(f, a)).norm());
        if (lengths.empty()) continue;
        const double factor = median(lengths) / rest_distance;
        all.push_back(factor);
        for (int k = j; k != a; k = skeleton.joints[k].parent) {
            factors[k].push_back(factor);
            c.samples[k] = std::max(c.samples[k], static_cast<int>(lengths.size()));
        }
    }
    if (all.empty())
        throw Error("cannot calibrate bone lengths: no frame sees both ends of any bone");
    c.overall_scale = median(all);
    c.skeleton = skeleton;
    c.scale.assign(n, c.overall_scale);
    for (int j = 0; j < n; ++j) {
        if (!factors[j].empty()) c.scale[j] = median(factors[j]);
        c.skeleton.joints[j].offset *= c.scale[j];
        if (c.skeleton.joints[j].end_site) *c.skeleton.joints[j].end_site *= c.scale[j];
    }
    return c;
}

int refine_bone_lengths(Skeleton& skeleton, const JointTargets& targets, const Clip& solved) {
    const int n = skeleton.joint_count();
    std::vector<std::vector<double>> lengths(n);
    std::vector<Eigen::Isometry3d> world;
    for (int f = 0; f < targets.frames && f < solved.frame_count(); ++f) {
        world_transforms(solved, f, world);
        for (int j = 1; j < n; ++j) {
            const int p = skeleton.joints[j].parent;
            if (!targets.targeted(j) || targets.targeted(p) || !targets.has(f, j)) continue;
            lengths[j].push_back((targets.at(f, j) - world[p].translation()).norm());
        }
    }
    int changed = 0;
    for (int j = 1; j < n; ++j) {
        Joint& joint = skeleton.joints[j];
        if (lengths[j].empty() || joint.offset.norm() < 1e-9) continue;
        joint.offset = joint.offset.normalized() * median(lengths[j]);
        ++changed;
    }
    return changed;
}

}  // namespace huecap
