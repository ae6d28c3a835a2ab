#pragma once
// A simple body for a skeleton: one capsule (or box) per bone, built in the rest pose and bound
// rigidly to the bone's parent joint. The glTF writer ships it as a skinned mesh so that engines
// show a body and treat the joints as a skeleton; the renderer can pose and draw it.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

namespace huecap {

enum class BodyMeshStyle { Capsule, Box, None };
// "capsule", "box", "none"; throws Error for anything else.
BodyMeshStyle parse_body_mesh_style(const std::string& text);
const char* body_mesh_style_name(BodyMeshStyle style);

struct BodyMeshOptions {
    BodyMeshStyle style = BodyMeshStyle::Capsule;
    // Radius as a fraction of the bone's length, clamped to [min, max] fractions of the
    // skeleton's rest height, so the body looks alike whatever the length unit.
    double radius_per_length = 0.16;
    double min_radius_per_height = 0.02;
    double max_radius_per_height = 0.035;
    // Bones shorter than this fraction of the rest height (zero-length helper joints) get none.
    double min_length_per_height = 0.001;
    int segments = 12;      // around the bone (capsule)
    int cap_rings = 4;      // latitude rings per hemispherical cap, pole excluded (capsule)
};

// Vertex data in the rest (bind) pose, in the skeleton's units. Triangles wind counter-clockwise
// seen from outside. Each vertex has up to four influences (joint index into the skeleton,
// weight); the weights of a vertex sum to 1 and unused slots have joint 0 and weight 0.
struct BodyMesh {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> normals;  // unit length
    std::vector<std::array<std::uint16_t, 4>> joints;
    std::vector<Eigen::Vector4f> weights;
    std::vector<std::uint32_t> indices;  // three per triangle

    int vertex_count() const { return static_cast<int>(positions.size()); }
    int triangle_count() const { return static_cast<int>(indices.size() / 3); }
    bool empty() const { return indices.empty(); }
};

// One shape per bone: from each joint to each of its children and to its End Site, weighted
// fully to that joint. Empty for BodyMeshStyle::None or when every bone is too short.
// Throws Error when the skeleton is invalid.
BodyMesh build_body_mesh(const Skeleton& skeleton, const BodyMeshOptions& options = {});

// Inverse bind matrices of the rest pose (the inverse of each joint's rest world transform).
std::vector<Eigen::Isometry3d> rest_inverse_bind_matrices(const Skeleton& skeleton);

// Linear blend skinning: the mesh posed by the joints' world transforms (world_transforms() in
// clip.hpp). positions and normals are resized to the vertex count.
void pose_body_mesh(const BodyMesh& mesh, const std::vector<Eigen::Isometry3d>& joint_world,
                    const std::vector<Eigen::Isometry3d>& inverse_bind,
                    std::vector<Eigen::Vector3f>& positions, std::vector<Eigen::Vector3f>& normals);

}  // namespace huecap
