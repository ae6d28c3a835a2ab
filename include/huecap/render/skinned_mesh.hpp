#pragma once
// Linear blend skinning for the preview: a character's own meshes (import/character.hpp),
// deformed by a posed skeleton, as world-space triangle meshes the renderer draws. The stick
// figure (body_scene.hpp) stays the look for skeletons without a mesh.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "huecap/import/character.hpp"
#include "huecap/render/scene.hpp"

namespace huecap::render {

// Per joint of `rest`, the matrix that carries a rest-pose world point to its posed place:
// posed_world[j] * rest_world[j]^-1, where the rest pose is world-aligned (identity rotations at
// the skeleton's rest positions), as the importer and the clips have it.
std::vector<Eigen::Isometry3d> skinning_transforms(const Skeleton& rest,
                                                   const std::vector<Eigen::Isometry3d>& posed_world);

// One mesh deformed: each vertex (and normal) the weighted sum of its joints' transforms.
// Normals are recomputed from the triangles when the mesh has none. Colour: the material's
// base colour, converted from linear to sRGB. Throws Error for joint indices outside `skin`.
TriangleMesh skin_mesh(const SkinnedMesh& mesh, const std::vector<Eigen::Isometry3d>& skin);

// Poses of a character's joints from a clip frame's world transforms, matched by joint name
// (clip_joint[j]: the clip joint driving character joint j, or -1). An unmatched joint follows
// its parent rigidly at its rest offset; an unmatched root stays at rest.
std::vector<int> match_joints(const Skeleton& character, const Skeleton& clip);
std::vector<Eigen::Isometry3d> character_pose(const Skeleton& character, const std::vector<int>& clip_joint,
                                              const std::vector<Eigen::Isometry3d>& clip_world);

// Adds every mesh of the character, skinned by `posed_world` (one per character joint).
void add_skinned_character(Scene& scene, const Character& character,
                           const std::vector<Eigen::Isometry3d>& posed_world);

}  // namespace huecap::render
