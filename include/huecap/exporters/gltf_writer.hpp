#pragma once
// glTF 2.0 writer (tinygltf): joint nodes with TRS, one animation with LINEAR samplers, a skin
// with inverse bind matrices and by default a simple skinned body (a capsule per bone).
#include <filesystem>

#include "huecap/clip.hpp"

namespace huecap {

struct GltfWriteOptions {
    bool binary = true;  // .glb; false writes .gltf with the buffer embedded as a data URI
    bool mesh = true;    // false: skeleton and animation only (`--mesh none`)
};

// Chooses binary from the extension (.glb / .gltf) unless told otherwise. Throws Error.
void write_gltf(const Clip& clip, const std::filesystem::path& path, const GltfWriteOptions& options);
void write_gltf(const Clip& clip, const std::filesystem::path& path);

}  // namespace huecap
