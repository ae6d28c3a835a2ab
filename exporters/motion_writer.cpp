#include "huecap/exporters/motion_writer.hpp"

#include "huecap/error.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"

namespace huecap {

std::string motion_extensions() { return ".bvh, .gltf, .glb, .fbx or .csv (world joint positions)"; }

bool is_motion_path(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    return ext == ".bvh" || ext == ".gltf" || ext == ".glb" || ext == ".fbx" || ext == ".csv";
}

void check_motion_path(const std::filesystem::path& path) {
    if (!is_motion_path(path)) throw Error(path.string() + ": motion is written as " + motion_extensions());
}

void write_motion(const Clip& clip, const std::filesystem::path& path, const MotionWriteOptions& options) {
    check_motion_path(path);
    clip.validate();
    const std::string ext = lower_extension(path);
    if (ext == ".bvh") return write_bvh(clip, path, options.bvh);
    if (ext == ".csv") return write_joints_csv(clip, path);
    if (ext == ".fbx") {
        FbxWriteOptions fbx = options.fbx;
        if (options.character) fbx.character = options.character;
        return write_fbx(clip, path, fbx);
    }
    GltfWriteOptions gltf = options.gltf;
    gltf.binary = ext == ".glb";
    if (options.character) gltf.character = options.character;
    write_gltf(clip, path, gltf);
}

}  // namespace huecap
