#include "huecap/clip.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "huecap/error.hpp"

namespace huecap {

void Clip::validate() const {
    skeleton.validate();
    const std::size_t joints = skeleton.joints.size();
    if (rotations.size() % joints != 0 || translations.size() != rotations.size())
        throw Error("clip has " + std::to_string(rotations.size()) + " rotations and " +
                    std::to_string(translations.size()) + " translations for " + std::to_string(joints) +
                    " joints: expected frames x joints of each");
    if (frame_count() > 0 && !(std::isfinite(rate) && rate > 0))
        throw Error("clip has frames but no positive frame rate (" + std::to_string(rate) + ")");
    for (int f = 0; f < frame_count(); ++f)
        for (int j = 0; j < joint_count(); ++j) {
            const Eigen::Quaterniond& q = rotation(f, j);
            if (!translation(f, j).allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-9)
                throw Error("clip frame " + std::to_string(f) + ", joint " + skeleton.joints[j].name +
                            ": non-finite translation or rotation (animation files cannot store missing values)");
        }
}

void Clip::resize(int frames) {
    const std::size_t n = static_cast<std::size_t>(frames) * skeleton.joints.size();
    translations.resize(n);
    rotations.assign(n, Eigen::Quaterniond::Identity());
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < joint_count(); ++j) translation(f, j) = skeleton.joints[j].offset;
}

bool leaves_rest(const Eigen::Vector3d& rest, const Eigen::Vector3d& translation) {
    return (translation - rest).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, rest.norm());
}

bool translation_leaves_rest(const Clip& clip, int joint) {
    const Eigen::Vector3d& rest = clip.skeleton.joints[joint].offset;
    for (int f = 0; f < clip.frame_count(); ++f)
        if (leaves_rest(rest, clip.translation(f, joint))) return true;
    return false;
}

bool translation_moves(const Clip& clip, int joint) {
    const Joint& j = clip.skeleton.joints[joint];
    return j.parent == kNoParent || j.has_position_channels() || translation_leaves_rest(clip, joint);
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


std::vector<std::string> translating_joints(const Clip& clip) {
    std::vector<std::string> out;
    for (int j = 0; j < clip.joint_count(); ++j)
        if (clip.skeleton.joints[j].has_position_channels() && translation_leaves_rest(clip, j))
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
