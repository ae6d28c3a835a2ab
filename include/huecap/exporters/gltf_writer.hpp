#pragma once
// glTF 2.0 writer (tinygltf): joint nodes with TRS, one animation with LINEAR samplers, a skin
// with inverse bind matrices and by default a simple skinned body (a capsule per bone).
//
// What a written file holds:
// - one node per joint, named after it, with the rest translation (the joint's offset) and
//   identity rotation; End Sites as extra leaf joints named "<joint>_End" (option end_sites);
// - a skin listing the joints (skeleton = the root joint) with the rest pose's inverse bind
//   matrices; a mesh node "body" at the scene root (never under a joint) carries the skinned body;
// - or, given a character mesh (character_mesh.hpp: a user's rig after retargeting), its parts
//   instead of the body: a node per part at the scene root (consecutive parts of one name, a
//   mesh split by material, share one node and mesh, a primitive each), skinned to the same
//   joints with the inverse bind matrices of the character's bind pose, at most four influences
//   per vertex, one pbrMetallicRoughness material per distinct material (baseColorFactor = its
//   base colour);
// - one animation "take": per joint a rotation channel (unit quaternions, kept in one hemisphere
//   frame to frame) and, for the root and every joint with position channels or moving
//   translations, a translation channel; key k at time k / rate seconds, LINEAR;
//   animation extras {"frame_rate", "first_frame"} keep the take's numbering;
// - .gltf: one JSON file with the buffer embedded as a base64 data URI (no .bin beside it, so the
//   file moves and is written atomically as one); .glb: the binary container.
// Lengths are written as the clip holds them (metres by huecap's convention), Y up, +Z forward.
#include <filesystem>
#include <optional>
#include <string>

#include "huecap/clip.hpp"
#include "huecap/exporters/body_mesh.hpp"
#include "huecap/exporters/character_mesh.hpp"

namespace huecap {

struct GltfWriteOptions {
    // true: .glb; false: .gltf with the buffer embedded as a data URI; unset: from the extension.
    std::optional<bool> binary;
    bool mesh = true;  // false: skeleton and animation only (`--mesh none`), whatever mesh_style says
    BodyMeshStyle mesh_style = BodyMeshStyle::Capsule;
    bool end_sites = true;  // End Sites as leaf joints "<joint>_End"
    bool pretty = false;    // indented JSON in .gltf files
    // The character's own skinned mesh, written instead of the simple body (mesh_style is then
    // unused; mesh = false still leaves every mesh out). Not owned; must outlive the call. Its
    // joints are found in the clip's skeleton by name.
    const CharacterMesh* character = nullptr;
};

// Written to a temporary file and renamed into place. Throws Error: for an unknown extension
// when binary is unset, an invalid skeleton, inconsistent clip sizes, non-finite values or a
// clip with frames but no positive rate; for a character mesh, as pack_character_part says.
void write_gltf(const Clip& clip, const std::filesystem::path& path, const GltfWriteOptions& options);
// Binary or not by the extension (.glb / .gltf).
void write_gltf(const Clip& clip, const std::filesystem::path& path);
// The file's bytes (binary unset counts as .glb).
std::string gltf_to_bytes(const Clip& clip, const GltfWriteOptions& options = {});

}  // namespace huecap
