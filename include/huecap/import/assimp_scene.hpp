#pragma once
// A file read through assimp (FBX, Collada, glTF/GLB, DirectX X, MD5, BVH, ...), kept open so
// that the skeleton, mesh and animation importers can all look at the same scene, together with
// how the file's coordinates become huecap's (metres, right-handed, Y up).
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>

struct aiScene;
struct aiNode;
namespace Assimp {
class Importer;
}

namespace huecap {

// Formats huecap reads through assimp, by extension (case-insensitive): .fbx .dae .gltf .glb
// .x .md5mesh .md5anim .ms3d .smd .ogex .3ds .obj ... BVH is read by huecap's own reader and is
// not listed, although assimp can read it.
bool is_assimp_file(const std::filesystem::path& path);

struct AssimpReadOptions {
    // FBX pivots, offsets and pre/post rotations: true (the default) keeps each as assimp's
    // `$AssimpFbx$` helper node, which the skeleton importer folds into its joint. false lets
    // assimp fold them itself, but assimp 5.2 then leaves the animation of a node with a pivot on
    // a helper node it removed, and the motion is lost.
    bool keep_fbx_pivot_nodes = true;
};

class AssimpScene {
public:
    // Reads the file. Throws Error "FILE: assimp cannot read it: REASON" (assimp's own reason)
    // for a missing, broken or unsupported file, or one holding no nodes.
    explicit AssimpScene(const std::filesystem::path& path, const AssimpReadOptions& options = {});
    ~AssimpScene();
    AssimpScene(const AssimpScene&) = delete;
    AssimpScene& operator=(const AssimpScene&) = delete;

    const aiScene& scene() const { return *scene_; }
    const std::filesystem::path& path() const { return path_; }
    // "fbx", "gltf", "collada", ... (the extension, lower case, without the dot; glb -> gltf).
    const std::string& format() const { return format_; }

    // File world coordinates -> huecap world (metres, Y up): FBX's UnitScaleFactor (centimetres
    // per file unit) and its UpAxis/FrontAxis/CoordAxis; identity for formats whose units and
    // axes assimp converts itself (glTF is Y-up metres by definition; Collada's <unit> and
    // <up_axis>, MD5's Z-up are applied by assimp).
    const Eigen::Affine3d& to_huecap() const { return to_huecap_; }
    double metres_per_unit() const { return metres_per_unit_; }
    std::string up_axis() const { return up_axis_; }  // "Y", "Z", "-Z", ... as the file says

private:
    std::filesystem::path path_;
    std::string format_;
    std::unique_ptr<Assimp::Importer> importer_;
    const aiScene* scene_ = nullptr;
    Eigen::Affine3d to_huecap_ = Eigen::Affine3d::Identity();
    double metres_per_unit_ = 1.0;
    std::string up_axis_ = "Y";
};

// A node's own transform (relative to its parent) as an Eigen affine transform.
Eigen::Affine3d local_transform(const aiNode& node);

}  // namespace huecap
