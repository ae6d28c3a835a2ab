#pragma once
// A rigged character read from a file (FBX from Mixamo, Blender, Maya; glTF from an engine;
// Collada, X, MD5...): its skeleton in the rest (bind) pose and its skinned meshes, in huecap's
// convention (metres, right-handed, Y up). The meshes are plain data, ready for the glTF writer
// and for linear blend skinning in the preview renderer.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

namespace huecap {

inline constexpr int kMaxInfluences = 4;

struct SkinnedMesh {
    std::string name;
    std::string material;
    Eigen::Vector4f base_colour{0.8f, 0.8f, 0.8f, 1.0f};  // linear RGBA
    // Per vertex, in world space at the rest pose (the skeleton's offsets), metres, Y up.
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> normals;                     // empty when the file has none
    std::vector<Eigen::Vector2f> uvs;                         // first UV set; empty when the file has none
    std::string texture;  // the material's base colour (diffuse) texture as the file names it, "" for none
    std::vector<std::array<int, kMaxInfluences>> joints;      // indices into the skeleton
    std::vector<std::array<float, kMaxInfluences>> weights;   // sum to 1; unused slots 0
    std::vector<std::uint32_t> indices;                       // triangles
};

struct Character {
    std::filesystem::path source;
    Skeleton skeleton;  // rest (bind) pose, world-aligned offsets, metres, Y up
    std::vector<SkinnedMesh> meshes;

    int vertex_count() const;
    int triangle_count() const;
};

// Reads skeleton and skinned meshes (see node_skeleton.hpp for the joint clean-up). A mesh
// vertex no bone influences is bound to the joint nearest its mesh's node (or the root).
// Throws Error with assimp's reason for unreadable files, or when the file has no skeleton.
Character import_character(const std::filesystem::path& path);

}  // namespace huecap
