#pragma once
// `--onto RIG [--map map.json]` for `huecap solve` and `huecap convert`: a motion retargeted onto
// the skeleton of a rig file, with the joint pairing chosen from the built-in name maps or the
// user's map file. The CLI's one call.
#include <filesystem>
#include <optional>

#include "huecap/clip.hpp"
#include "huecap/import/retarget.hpp"

namespace huecap {

// The rest skeleton of a rig file: FBX, Collada, glTF/GLB, X, MD5... through assimp (bind pose,
// metres), or a BVH's hierarchy (its offsets as metres). Throws Error.
Skeleton read_rig_skeleton(const std::filesystem::path& rig);

// Throws Error (unreadable rig or map, no name map fits, nothing paired).
Clip retarget_onto(const Clip& motion, const std::filesystem::path& rig,
                   const std::optional<std::filesystem::path>& map_file = std::nullopt,
                   RetargetReport* report = nullptr);

}  // namespace huecap
