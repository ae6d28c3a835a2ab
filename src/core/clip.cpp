#include "huecap/clip.hpp"

#include <algorithm>

namespace huecap {

void Clip::resize(int frames) {
    const std::size_t n = static_cast<std::size_t>(frames) * skeleton.joints.size();
    translations.resize(n);
    rotations.assign(n, Eigen::Quaterniond::Identity());
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < joint_count(); ++j) translation(f, j) = skeleton.joints[j].offset;
}

void world_transforms(const Clip& clip, int frame, std::vector<Eigen::Isometry3d>& out) {
    const int n = clip.joint_count();
    out.resize(n);
    for (int j = 0; j < n; ++j) {
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.translation() = clip.translation(frame, j);
        local.linear() = clip.rotation(frame, j).toRotationMatrix();
        const int parent = clip.skeleton.joints[j].parent;
        out[j] = parent == kNoParent ? local : out[parent] * local;
    }
}

bool translation_moves(const Clip& clip, int joint) {
    const Eigen::Vector3d& rest = clip.skeleton.joints[joint].offset;
    const double tolerance = 1e-9 * std::max(1.0, rest.norm());
    for (int f = 0; f < clip.frame_count(); ++f)
        if ((clip.translation(f, joint) - rest).cwiseAbs().maxCoeff() > tolerance) return true;
    return false;
}

std::vector<std::string> translating_joints(const Clip& clip) {
    std::vector<std::string> out;
    for (int j = 0; j < clip.joint_count(); ++j)
        if (clip.skeleton.joints[j].has_position_channels() && translation_moves(clip, j))
            out.push_back(clip.skeleton.joints[j].name);
    return out;
}

std::vector<Eigen::Vector3d> world_positions(const Clip& clip, int frame) {
    std::vector<Eigen::Isometry3d> t;
    world_transforms(clip, frame, t);
    std::vector<Eigen::Vector3d> p(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) p[i] = t[i].translation();
    return p;
}

}  // namespace huecap
