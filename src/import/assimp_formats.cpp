#include "huecap/import/assimp_formats.hpp"

#include <algorithm>
#include <iterator>

#include "huecap/io/read.hpp"

namespace huecap {

AssimpFormat assimp_format_by_extension(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    if (ext.empty() || ext == ".bvh" || ext == ".c3d" || ext == ".trc" || ext == ".csv" || ext == ".json")
        return AssimpFormat::no;
    static const char* const known[] = {".fbx", ".dae", ".gltf", ".glb", ".x", ".md5mesh",
                                        ".md5anim", ".ms3d", ".smd", ".ogex", ".3ds", ".obj",
                                        ".blend", ".md2", ".md3", ".mdl", ".ply", ".stl"};
    if (std::find(std::begin(known), std::end(known), ext) != std::end(known)) return AssimpFormat::yes;
    return AssimpFormat::ask_assimp;
}

}  // namespace huecap
