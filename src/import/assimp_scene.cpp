#include "huecap/import/assimp_scene.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <optional>

#include "huecap/error.hpp"
#include "huecap/import/assimp_formats.hpp"
#include "huecap/io/read.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

// A numeric metadata entry whatever its stored type (FBX stores axes as int32, the unit as
// float or double depending on the writer).
std::optional<double> metadata_number(const aiMetadata* meta, const char* key) {
    if (!meta) return std::nullopt;
    const aiMetadataEntry* entry = nullptr;
    for (unsigned i = 0; i < meta->mNumProperties && !entry; ++i)
        if (std::string(meta->mKeys[i].C_Str()) == key) entry = &meta->mValues[i];
    if (!entry || !entry->mData) return std::nullopt;
    switch (entry->mType) {
        case AI_BOOL: return *static_cast<const bool*>(entry->mData) ? 1.0 : 0.0;
        case AI_INT32: return *static_cast<const std::int32_t*>(entry->mData);
        case AI_UINT64: return static_cast<double>(*static_cast<const std::uint64_t*>(entry->mData));
        case AI_FLOAT: return *static_cast<const float*>(entry->mData);
        case AI_DOUBLE: return *static_cast<const double*>(entry->mData);
        default: return std::nullopt;
    }
}

}  // namespace

bool is_assimp_file(const fs::path& path) {
    switch (assimp_format_by_extension(path)) {
        case AssimpFormat::no: return false;
        case AssimpFormat::yes: return true;
        case AssimpFormat::ask_assimp: break;
    }
    return Assimp::Importer().IsExtensionSupported(lower_extension(path).c_str());
}

Eigen::Affine3d local_transform(const aiNode& node) {
    const aiMatrix4x4& m = node.mTransformation;
    Eigen::Matrix4d e;
    e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
        m.d4;
    return Eigen::Affine3d(e);
}

AssimpScene::AssimpScene(const fs::path& path, const AssimpReadOptions& options)
    : path_(path), importer_(std::make_unique<Assimp::Importer>()) {
    format_ = lower_extension(path);
    if (!format_.empty()) format_.erase(0, 1);
    if (format_ == "glb") format_ = "gltf";
    if (format_ == "dae") format_ = "collada";
    if (!fs::exists(path)) throw Error(path.string() + ": no such file");
    if (fs::is_directory(path)) throw Error(path.string() + ": is a folder, not a file");

    // Keep FBX pivots out of the node tree where assimp can: the rest are folded later.
    importer_->SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, options.keep_fbx_pivot_nodes);
    importer_->SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ALL_MATERIALS, false);
    // Collada nodes carry an id ("Armature_mixamorig_Hips") and a name ("mixamorig:Hips"): the
    // name is what Blender and other tools show.
    importer_->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
    const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                           aiProcess_LimitBoneWeights | aiProcess_SortByPType |
                           aiProcess_ValidateDataStructure;
    scene_ = importer_->ReadFile(path.string(), flags);
    if (!scene_) {
        std::string reason = importer_->GetErrorString();
        if (reason.empty()) reason = "unknown reason";
        throw Error(path.string() + ": assimp cannot read it: " + reason);
    }
    if (!scene_->mRootNode)
        throw Error(path.string() + ": assimp cannot read it: the file holds no scene nodes");

    // FBX keeps its units and axes in the global settings; assimp reports them as metadata and
    // leaves the coordinates as they are.
    if (format_ == "fbx") {
        const aiMetadata* meta = scene_->mMetaData;
        const double cm_per_unit = metadata_number(meta, "UnitScaleFactor").value_or(1.0);
        if (!(cm_per_unit > 0))
            throw Error(path.string() + ": FBX UnitScaleFactor is " + std::to_string(cm_per_unit) +
                        ", expected a positive number of centimetres per unit");
        metres_per_unit_ = cm_per_unit / 100.0;
        auto axis = [&](const char* key, const char* sign_key, int fallback) {
            int a = static_cast<int>(metadata_number(meta, key).value_or(fallback));
            int s = metadata_number(meta, sign_key).value_or(1.0) < 0 ? -1 : 1;
            if (a < 0 || a > 2) a = fallback;
            return std::pair<int, int>(a, s);
        };
        const auto up = axis("UpAxis", "UpAxisSign", 1);
        const auto front = axis("FrontAxis", "FrontAxisSign", 2);
        const auto coord = axis("CoordAxis", "CoordAxisSign", 0);
        Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
        if (up.first != front.first && up.first != coord.first && front.first != coord.first) {
            m(0, coord.first) = coord.second;  // huecap X: the file's right axis
            m(1, up.first) = up.second;        // huecap Y: the file's up axis
            m(2, front.first) = front.second;  // huecap Z: the file's front axis
        } else {
            m.setIdentity();
        }
        static const char* const names[] = {"X", "Y", "Z"};
        up_axis_ = std::string(up.second < 0 ? "-" : "") + names[up.first];
        to_huecap_.linear() = metres_per_unit_ * m;
    }
}

AssimpScene::~AssimpScene() = default;

}  // namespace huecap
