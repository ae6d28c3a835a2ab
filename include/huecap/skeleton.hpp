#pragma once
// A joint hierarchy: joints in depth-first order with parent[i] < i, so a single forward pass
// computes world transforms. Rest offsets are in metres in the parent's frame, Y up.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "huecap/rotation.hpp"

namespace huecap {

inline constexpr int kNoParent = -1;

// One BVH channel. Position channels on a joint replace its rest offset for that frame.
enum class Channel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

const char* channel_name(Channel c);
bool is_rotation(Channel c);
Axis channel_axis(Channel c);

struct Joint {
    std::string name;
    int parent = kNoParent;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // rest offset from the parent, metres
    std::vector<Channel> channels;                     // BVH channel layout, in file order
    std::optional<Eigen::Vector3d> end_site;           // BVH "End Site" offset, metres
    // A free joint: its position channels vary over the take (the BVH reader sets it; constant
    // position channels are read as the offset). The root usually translates; a joint below it
    // that does (Bandai-Namco's Hips under a still joint_Root) is solved as the root of its
    // subtree (see solve/reroot.hpp).
    bool translates = false;

    bool has_position_channels() const;
    // Rotation axes in the order the channels list them (ZXY when the joint has none).
    RotationOrder rotation_order() const;
};

struct Skeleton {
    std::vector<Joint> joints;

    int joint_count() const { return static_cast<int>(joints.size()); }
    // Index of a joint by exact name, or -1.
    int find(const std::string& name) const;
    std::vector<int> children(int joint) const;
    // Throws Error when parents are not depth-first (parent[i] < i), names repeat or are empty.
    void validate() const;
    // Rest-pose world positions of all joints (rotations identity).
    std::vector<Eigen::Vector3d> rest_positions() const;
    // Root-to-top height of the rest pose's joints and end sites (for scale-relative tolerances).
    double rest_height() const;
};

// Channel layouts huecap writes by default: root Xposition Yposition Zposition + rotations,
// other joints rotations only, rotations Zrotation Xrotation Yrotation.
std::vector<Channel> default_channels(bool with_position, const RotationOrder& order = kOrderZXY);

}  // namespace huecap
