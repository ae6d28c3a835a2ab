#pragma once
// Assimp scene -> the skeleton a Blender user sees.
//
// Which nodes are joints: the bones of skinned meshes and the nodes animation channels drive,
// and every node on the way between them. Then, the documented clean-up:
//  - assimp's `$AssimpFbx$` helper nodes (pivots, pre/post rotations) are folded into the joint
//    below them, so "Hips_$AssimpFbx$_Translation" + "Hips" is the one joint "Hips";
//  - container nodes above the root joint (the FBX Null that is Blender's armature object, the
//    scene root, mesh nodes) are not joints: their transform is part of the world;
//  - Blender's "_end" leaf bones (FBX export option "add leaf bones") become End Sites;
//  - names are kept as in the file ("mixamorig:Hips"); a repeated name gets ".001", as Blender
//    does.
// The rest pose is the bind pose of the skin (inverse bind matrices) where a joint has one, the
// node's own transform otherwise. huecap's skeletons have identity rest rotations, so the rest
// pose is stored as world-aligned offsets (metres, Y up), and each joint's world rest rotation
// in the file is kept to express animations relative to it.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

struct aiNode;

namespace huecap {

class AssimpScene;

struct NodeSkeleton {
    Skeleton skeleton;                    // world-aligned rest pose, metres, Y up
    std::vector<const aiNode*> nodes;     // the node of each joint
    std::vector<Eigen::Isometry3d> rest;  // each joint's world rest (bind) transform, huecap axes
    std::vector<std::string> file_names;  // names as assimp gave them, before clean-up
};

// Throws Error naming the file when the scene holds no skeleton (no bones, no animated nodes).
NodeSkeleton build_node_skeleton(const AssimpScene& scene);

// True for assimp's helper nodes ("Hips_$AssimpFbx$_PreRotation").
bool is_assimp_helper_node(const std::string& name);

}  // namespace huecap
