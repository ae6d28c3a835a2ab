#pragma once
// A user's skinned character (--onto) in an FBX scene, the records Blender's exporter writes
// for an armature-deformed mesh: per mesh a Model (Mesh) and its Geometry (control points,
// triangles, normals and UVs by polygon vertex, a material per polygon), its Materials, a Skin deformer
// with one Cluster per joint that weighs its vertices (Indexes, Weights, Transform,
// TransformLink), and one BindPose for every mesh and joint.
#include <cstdint>
#include <vector>

#include "fbx_scene.hpp"
#include "huecap/exporters/character_mesh.hpp"

namespace huecap::export_detail {

// `joint_models`: the LimbNode model id of each joint of `skeleton` (the clip's). Parts with one
// name become one mesh with a material per part; vertices of a mesh that share their position
// and their (packed) influences become one control point, as the character's own file had them
// before an importer split them by face. Throws Error as pack_character_part says.
void add_fbx_character(FbxScene& scene, const CharacterMesh& mesh, const Skeleton& skeleton,
                       const std::vector<std::int64_t>& joint_models);

}  // namespace huecap::export_detail
