#pragma once
// With `--onto RIG`: the rig's own skinned mesh and materials for the glTF writer, so the GLB
// drops into an engine as the user's animated character rather than huecap's capsule body.
#include <optional>
#include <string>

#include "huecap/exporters/character_mesh.hpp"

namespace huecap::cli {

// The skinned meshes of a rig read through assimp (FBX, DAE, glTF/GLB, X, MD5...), bound to the
// rig's bind pose; nullopt for no rig, a BVH rig or a rig without meshes. Throws Error.
std::optional<CharacterMesh> rig_character_mesh(const std::string& rig);

}  // namespace huecap::cli
