#pragma once
// The one place that picks a motion writer by the output's extension, as write_markers does for
// markers: .bvh, .gltf / .glb, .fbx, and .csv (world joint positions). `huecap solve` and
// `huecap convert` both write through it.
#include <filesystem>
#include <string>

#include "huecap/clip.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"

namespace huecap {

struct MotionWriteOptions {
    BvhWriteOptions bvh;    // .bvh
    GltfWriteOptions gltf;  // .gltf / .glb (binary is taken from the extension)
    FbxWriteOptions fbx;    // .fbx
    // A user's skinned character (--onto): glTF and FBX carry it instead of the simple body.
    // Not owned; must outlive the call.
    const CharacterMesh* character = nullptr;
};

// Extensions write_motion accepts, for messages.
std::string motion_extensions();
// Whether write_motion writes this path (by its extension, any case).
bool is_motion_path(const std::filesystem::path& path);
// Throws Error naming the path and the extensions huecap writes when it writes no motion there,
// so a command can refuse before it does any work.
void check_motion_path(const std::filesystem::path& path);
// Validates the clip (Clip::validate), then writes it atomically in the format of the extension.
void write_motion(const Clip& clip, const std::filesystem::path& path, const MotionWriteOptions& options = {});

}  // namespace huecap
