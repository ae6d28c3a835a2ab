#pragma once
// Euler angles <-> quaternions for the rotation orders BVH files use. An order lists the axes
// as they appear in a BVH CHANNELS line ("Zrotation Xrotation Yrotation" is {Z, X, Y}); the
// rotation is R = R(first) * R(second) * R(third), applied to column vectors, which is how
// BVH readers (Blender's among them) compose the channels.
#include <Eigen/Geometry>
#include <array>
#include <string>

namespace huecap {

enum class Axis { X = 0, Y = 1, Z = 2 };
using RotationOrder = std::array<Axis, 3>;

inline constexpr RotationOrder kOrderZXY{Axis::Z, Axis::X, Axis::Y};

char axis_letter(Axis axis);
std::string order_name(const RotationOrder& order);  // "ZXY"

// Angles in degrees, in the order's own sequence (angles[0] belongs to order[0]).
Eigen::Quaterniond euler_to_quaternion(const RotationOrder& order, const Eigen::Vector3d& degrees);
// Inverse of euler_to_quaternion; angles in degrees, the middle one in [-90, 90].
Eigen::Vector3d quaternion_to_euler(const RotationOrder& order, const Eigen::Quaterniond& q);

// Of the Euler triples equivalent to `angles` (degrees, in any order's sequence: (a, b, c) and
// (a + 180, 180 - b, c + 180), each shifted by whole turns), the one nearest `previous`: no
// 360-degree jumps between frames, so interpolating importers do not spin a joint around.
Eigen::Vector3d nearest_equivalent_euler(const Eigen::Vector3d& angles, const Eigen::Vector3d& previous);

// q or -q, whichever is nearer to `previous`: keeps a sequence in one hemisphere so that
// interpolation between keys takes the short way.
Eigen::Quaterniond same_hemisphere(const Eigen::Quaterniond& q, const Eigen::Quaterniond& previous);

}  // namespace huecap
