#pragma once
// Skeleton templates: a joint hierarchy in the rest pose (T-pose, metres, Y up, facing +Z, the
// character's left is +X) plus what the solver needs beyond a BVH hierarchy: hinge joints with
// their axis and range, and the anatomical role of joints for bend angles. Shipped templates are
// skeletons/<name>.skeleton.json (format in skeletons/README.md); any BVH file works too.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

namespace huecap {

// A one-axis joint (knee, elbow): local rotation = rotation about `axis` (in the joint's own
// frame) by an angle in [min_degrees, max_degrees].
struct Hinge {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
    double min_degrees = -180.0;
    double max_degrees = 180.0;
};

// The signed angle of a hinge's local rotation `q` about its `axis` (radians; q and -q alike).
double hinge_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis);


// Anatomical roles the bend angles use. A template maps each to one of its joints (or none).
enum class Role {
    Pelvis, Chest, Neck, Head,
    LeftShoulder, LeftElbow, LeftWrist, RightShoulder, RightElbow, RightWrist,
    LeftHip, LeftKnee, LeftAnkle, LeftToe, RightHip, RightKnee, RightAnkle, RightToe,
    Count
};
inline constexpr int kRoleCount = static_cast<int>(Role::Count);
// "pelvis", "l_shoulder", ... (the paper15 joint names).
const char* role_name(Role role);

struct SkeletonTemplate {
    std::string name;
    std::string description;
    Skeleton skeleton;                  // offsets in metres, default BVH channels when unset
    std::vector<std::optional<Hinge>> hinges;  // one per joint
    std::vector<int> roles = std::vector<int>(kRoleCount, -1);  // joint index per Role or -1

    int role(Role r) const { return roles[static_cast<int>(r)]; }
};

// Parses a skeleton template document; throws ParseError naming `source` and the place.
SkeletonTemplate parse_skeleton_template(const std::string& json_text, const std::string& source);
// A .skeleton.json / .json file, or a .bvh file (read with read_motion; no hinges, roles guessed
// as template_from_skeleton does).
SkeletonTemplate load_skeleton_template(const std::filesystem::path& file);
// A shipped template by name ("paper15", "body", "gait2392") or a path.
SkeletonTemplate find_skeleton_template(const std::string& name_or_path);
std::vector<std::string> shipped_skeleton_templates();

// A template around a plain skeleton (from a BVH): no hinges, roles guessed from the joint name
// maps (skeletons/maps, huecap/io/name_map.hpp): the maps in order of fit to the rig, each role
// from the first map that names one of its joints; the pelvis is joint 0 when no map names one,
// the chest the joint the neck hangs from when none is named or the neck hangs lower. Throws
// Error when the maps folder is missing.
SkeletonTemplate template_from_skeleton(const Skeleton& skeleton, const std::string& name);

}  // namespace huecap
