#include "huecap/solve/reroot.hpp"

#include "huecap/error.hpp"

namespace huecap {

namespace {

// One past the last descendant of `joint` (depth-first order keeps a subtree contiguous).
int subtree_end(const Skeleton& s, int joint) {
    int end = joint + 1;
    while (end < s.joint_count()) {
        int p = s.joints[end].parent;
        while (p > joint) p = s.joints[p].parent;
        if (p != joint) break;
        ++end;
    }
    return end;
}

// Rest-pose world position of `joint` (rotations identity: the sum of offsets up the chain).
Eigen::Vector3d rest_world(const Skeleton& s, int joint) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int j = joint; j != kNoParent; j = s.joints[j].parent) p += s.joints[j].offset;
    return p;
}

}  // namespace

int free_joint_below_root(const Skeleton& skeleton) {
    if (skeleton.joints.empty() || skeleton.joints[0].translates) return -1;
    for (int j = 1; j < skeleton.joint_count(); ++j) {
        if (!skeleton.joints[j].translates) continue;
        bool still_above = true;
        for (int p = skeleton.joints[j].parent; p != kNoParent; p = skeleton.joints[p].parent)
            still_above = still_above && !skeleton.joints[p].translates;
        if (still_above) return j;
    }
    return -1;
}

SkeletonTemplate subtree_template(const SkeletonTemplate& full, int joint) {
    const Skeleton& s = full.skeleton;
    if (joint < 0 || joint >= s.joint_count()) throw Error("subtree_template: no joint " + std::to_string(joint));
    const int end = subtree_end(s, joint);
    SkeletonTemplate t;
    t.name = full.name;
    t.description = full.description;
    for (int j = joint; j < end; ++j) {
        Joint copy = s.joints[j];
        copy.parent = j == joint ? kNoParent : copy.parent - joint;
        if (j == joint) copy.offset = rest_world(s, joint);
        t.skeleton.joints.push_back(std::move(copy));
        t.hinges.push_back(j < static_cast<int>(full.hinges.size()) ? full.hinges[j] : std::nullopt);
    }
    for (int r = 0; r < kRoleCount; ++r) {
        const int j = full.roles[r];
        t.roles[r] = j >= joint && j < end ? j - joint : -1;
    }
    t.skeleton.validate();
    return t;
}

Clip clip_in_full_rig(const Clip& subtree, const Skeleton& full, int joint) {
    const int n = subtree.joint_count();
    if (joint < 0 || subtree_end(full, joint) - joint != n)
        throw Error("clip_in_full_rig: the clip's " + std::to_string(n) + " joints are not the subtree of joint " +
                    std::to_string(joint));
    Clip out;
    out.skeleton = full;
    for (int i = 1; i < n; ++i) out.skeleton.joints[joint + i].offset = subtree.skeleton.joints[i].offset;
    out.rate = subtree.rate;
    out.first_frame = subtree.first_frame;
    out.resize(subtree.frame_count());
    const int parent = full.joints[joint].parent;
    const Eigen::Vector3d parent_at_rest = parent == kNoParent ? Eigen::Vector3d::Zero() : rest_world(full, parent);
    for (int f = 0; f < subtree.frame_count(); ++f)
        for (int i = 0; i < n; ++i) {
            out.translation(f, joint + i) = i == 0 ? Eigen::Vector3d(subtree.translation(f, 0) - parent_at_rest)
                                                   : subtree.translation(f, i);
            out.rotation(f, joint + i) = subtree.rotation(f, i);
        }
    return out;
}

SolveResult solve_rerooted(const MarkerSequence& markers, const MarkerSet& set, const SkeletonTemplate& skeleton,
                           int joint, const SolveOptions& options, const MarkerSequence* static_trial) {
    const SkeletonTemplate sub = subtree_template(skeleton, joint);
    MarkerSet sub_set = set;
    sub_set.joints.clear();
    for (const JointFormula& f : set.joints)
        if (sub.skeleton.find(f.joint) >= 0) sub_set.joints.push_back(f);
    SolveResult r = solve_markers(markers, sub_set, sub, options, static_trial);

    SolveResult out;
    out.clip = clip_in_full_rig(r.clip, skeleton.skeleton, joint);
    out.skeleton = skeleton;
    out.skeleton.skeleton = out.clip.skeleton;
    out.targets = std::move(r.targets);
    out.report = std::move(r.report);
    out.report.joints = out.clip.joint_count();
    out.report.skeleton = skeleton.name;
    out.angles = compute_bend_angles(out.clip, out.skeleton.roles);
    return out;
}

}  // namespace huecap
