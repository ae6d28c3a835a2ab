#pragma once
// Clips built in the tests, independent of any reader: a small body with every feature the
// exporters must carry (mixed rotation orders, a 6-channel root, a non-root joint with position
// channels, a zero-length helper joint, End Sites) and a long chain.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "huecap/clip.hpp"
#include "huecap/rotation.hpp"

namespace huecap::test {

inline Joint make_joint(const std::string& name, int parent, const Eigen::Vector3d& offset,
                        std::vector<Channel> channels) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    return j;
}

// 11 joints, 4 End Sites, `frames` frames at `rate`. Every other frame stores -q for q, as
// some solvers and readers do, so the writer's hemisphere handling is exercised.
inline Clip make_mixed_clip(int frames = 48, double rate = 30.0) {
    const RotationOrder zyx{Axis::Z, Axis::Y, Axis::X}, xyz{Axis::X, Axis::Y, Axis::Z},
        yxz{Axis::Y, Axis::X, Axis::Z};
    Clip clip;
    auto& joints = clip.skeleton.joints;
    joints.push_back(make_joint("Hips", kNoParent, {0, 0, 0}, default_channels(true, zyx)));
    joints.push_back(make_joint("HipHelper", 0, {0, 0, 0}, default_channels(false, xyz)));  // zero length
    joints.push_back(make_joint("LeftUpLeg", 1, {0.09, -0.06, 0.01}, default_channels(false)));
    joints.push_back(make_joint("LeftLeg", 2, {0.0, -0.42, 0.01}, default_channels(false, yxz)));
    joints.push_back(make_joint("LeftFoot", 3, {0.0, -0.41, -0.03}, default_channels(false, zyx)));
    joints.back().end_site = Eigen::Vector3d(0, -0.05, 0.15);
    joints.push_back(make_joint("RightUpLeg", 0, {-0.09, -0.06, 0.01}, default_channels(false)));
    joints.push_back(make_joint("RightLeg", 5, {0.0, -0.42, 0.01}, default_channels(false, xyz)));
    joints.back().end_site = Eigen::Vector3d(0, -0.45, 0.0);
    joints.push_back(make_joint("Spine", 0, {0, 0.12, -0.01}, default_channels(false, zyx)));
    joints.push_back(make_joint("Head", 7, {0, 0.45, 0.02}, default_channels(false)));
    joints.back().end_site = Eigen::Vector3d(0, 0.2, 0);
    // A hand-held prop tracked on its own: position channels on a non-root joint.
    joints.push_back(make_joint("Prop", 7, {0.3, 0.2, 0.1}, default_channels(true, yxz)));
    joints.push_back(make_joint("PropTip", 9, {0.0, 0.25, 0.0}, default_channels(false)));
    joints.back().end_site = Eigen::Vector3d(0, 0.05, 0);

    clip.rate = rate;
    clip.first_frame = 1;
    clip.resize(frames);
    for (int f = 0; f < frames; ++f) {
        const double t = f / rate;
        clip.translation(f, 0) = Eigen::Vector3d(0.3 * std::sin(t), 0.95 + 0.03 * std::cos(6 * t), 1.2 * t);
        clip.translation(f, 9) = joints[9].offset + Eigen::Vector3d(0.05 * std::sin(3 * t), 0.02 * t, 0);
        for (int j = 0; j < clip.joint_count(); ++j) {
            const Eigen::Vector3d degrees(40 * std::sin(2.1 * t + j), 25 * std::cos(1.3 * t + 0.5 * j),
                                          60 * std::sin(0.7 * t - j) + (j == 0 ? 200 * t : 0));
            Eigen::Quaterniond q = euler_to_quaternion(joints[j].rotation_order(), degrees);
            if (f % 2 == 1) q.coeffs() = -q.coeffs();
            clip.rotation(f, j) = q;
        }
    }
    return clip;
}

// The first `frames` frames of a clip (real takes cut to a few seconds keep the tests short).
inline Clip first_frames(Clip clip, int frames) {
    frames = std::min(frames, clip.frame_count());
    const std::size_t n = static_cast<std::size_t>(frames) * clip.joint_count();
    clip.translations.resize(n);
    clip.rotations.resize(n);
    return clip;
}

// The six Euler orders a BVH CHANNELS line can list.
inline const std::array<RotationOrder, 6>& all_rotation_orders() {
    static const std::array<RotationOrder, 6> orders{
        RotationOrder{Axis::X, Axis::Y, Axis::Z}, RotationOrder{Axis::X, Axis::Z, Axis::Y},
        RotationOrder{Axis::Y, Axis::X, Axis::Z}, RotationOrder{Axis::Y, Axis::Z, Axis::X},
        RotationOrder{Axis::Z, Axis::X, Axis::Y}, RotationOrder{Axis::Z, Axis::Y, Axis::X}};
    return orders;
}

// One of a family of rigs (variant 0..5) whose joints use every rotation order: joint j has
// order (j + variant) mod 6, so across the family every joint has every order. Bones point
// along all three axes and every joint turns by tens of degrees about all three at once, so
// reading any joint's angles in the wrong order moves the joints below it by centimetres.
inline Clip make_rotation_order_clip(int variant, int frames = 30, double rate = 30.0) {
    const auto& orders = all_rotation_orders();
    auto order = [&](int j) { return orders[(j + variant) % orders.size()]; };
    Clip clip;
    auto& joints = clip.skeleton.joints;
    joints.push_back(make_joint("Root", kNoParent, {0, 0, 0}, default_channels(true, order(0))));
    joints.push_back(make_joint("Spine", 0, {0, 0.25, 0.02}, default_channels(false, order(1))));
    joints.push_back(make_joint("Chest", 1, {0.01, 0.25, -0.03}, default_channels(false, order(2))));
    joints.push_back(make_joint("Arm", 2, {0.3, 0.05, 0.0}, default_channels(false, order(3))));
    joints.push_back(make_joint("Forearm", 3, {0.0, -0.05, 0.28}, default_channels(false, order(4))));
    joints.back().end_site = Eigen::Vector3d(0.2, 0.0, 0.05);
    joints.push_back(make_joint("Leg", 0, {-0.1, -0.05, 0}, default_channels(false, order(5))));
    joints.push_back(make_joint("Shin", 5, {0.0, -0.4, 0.05}, default_channels(false, order(6))));
    joints.back().end_site = Eigen::Vector3d(0.0, -0.05, 0.15);
    clip.rate = rate;
    clip.resize(frames);
    for (int f = 0; f < frames; ++f) {
        const double t = f / rate;
        clip.translation(f, 0) = Eigen::Vector3d(0.2 * t, 1.0 + 0.02 * std::sin(5 * t), -0.3 * t);
        for (int j = 0; j < clip.joint_count(); ++j) {
            const Eigen::Vector3d degrees(50 * std::sin(1.7 * t + j + variant), 35 + 30 * std::cos(2.3 * t + 0.4 * j),
                                          -45 + 40 * std::sin(1.1 * t - 0.7 * j));
            clip.rotation(f, j) = euler_to_quaternion(joints[j].rotation_order(), degrees);
        }
    }
    return clip;
}

// A chain of `joints` joints (more than 256 needs 16-bit JOINTS_0), bending a little each frame.
inline Clip make_chain_clip(int joints, int frames, double rate = 24.0) {
    Clip clip;
    for (int j = 0; j < joints; ++j)
        clip.skeleton.joints.push_back(make_joint("j" + std::to_string(j), j - 1,
                                                  j == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0.01, 0),
                                                  default_channels(j == 0)));
    clip.skeleton.joints.back().end_site = Eigen::Vector3d(0, 0.01, 0);
    clip.rate = rate;
    clip.resize(frames);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < joints; ++j)
            clip.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * f, Eigen::Vector3d::UnitZ()));
    return clip;
}

}  // namespace huecap::test
