#pragma once
// Which files huecap reads through assimp, judged by the extension alone, so that code without
// assimp loaded (the huecap front) can tell too. is_assimp_file() (assimp_scene.hpp) decides.
#include <filesystem>

namespace huecap {

enum class AssimpFormat {
    no,        // huecap reads it itself (.bvh, .c3d, .trc, .csv, .json) or it has no extension
    yes,       // a format huecap reads through assimp: .fbx .dae .gltf .glb .x .md5mesh ...
    ask_assimp // an extension only assimp itself can judge
};

AssimpFormat assimp_format_by_extension(const std::filesystem::path& path);

}  // namespace huecap
