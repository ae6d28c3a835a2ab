#include "fbx_character.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <unordered_map>

#include "huecap/error.hpp"

namespace huecap::export_detail {

namespace {

// Versions of the records, as Blender's exporter writes them (fbx_utils.py).
constexpr int kGeometryVersion = 124;
constexpr int kLayerElementVersion = 101;
constexpr int kLayerVersion = 100;
constexpr int kMaterialVersion = 102;
constexpr int kTextureVersion = 202;
constexpr int kSkinVersion = 101;
constexpr int kClusterVersion = 100;
constexpr int kPoseVersion = 100;

// An FBX matrix: 16 doubles, column by column, lengths in centimetres.
std::vector<double> fbx_matrix(const Eigen::Isometry3d& metres) {
    Eigen::Matrix4d m = metres.matrix();
    m.block<3, 1>(0, 3) *= kCentimetresPerMetre;
    return std::vector<double>(m.data(), m.data() + 16);
}

// One mesh of the file: the character's parts that share a name.
struct MeshGroup {
    std::string name;
    std::vector<const CharacterMeshPart*> parts;
};

std::vector<MeshGroup> group_by_name(const CharacterMesh& mesh) {
    std::vector<MeshGroup> out;
    for (const CharacterMeshPart& part : mesh.parts) {
        if (part.indices.empty()) continue;
        auto it = std::find_if(out.begin(), out.end(), [&](const MeshGroup& g) { return g.name == part.name; });
        if (it == out.end()) it = out.insert(out.end(), MeshGroup{part.name, {}});
        it->parts.push_back(&part);
    }
    return out;
}

// The file's materials, one per distinct name and colour, in order of first use.
class Materials {
public:
    explicit Materials(FbxScene& scene) : scene_(scene) {}

    std::int64_t id_of(const CharacterMeshPart& part) {
        const std::string name = part.material.empty() ? part.name : part.material;
        std::string key = name + '\0' + part.texture + '\0';
        key.append(reinterpret_cast<const char*>(part.base_colour.data()), sizeof(float) * 4);
        if (auto it = ids_.find(key); it != ids_.end()) return it->second;
        const std::int64_t id = scene_.id();
        ids_.emplace(key, id);
        FbxNode& m = scene_.add_object(kMaterial);
        m.add_int64(id).add_string(fbx_name_class(name, "Material")).add_string("");
        m.add_child("Version").add_int32(kMaterialVersion);
        m.add_child("ShadingModel").add_string("Phong");
        m.add_child("MultiLayer").add_int32(0);
        FbxNode& props = m.add_child("Properties70");
        const Eigen::Vector4d c = part.base_colour.cast<double>();  // linear, as FBX and Blender keep it
        fbx_property(props, "ShadingModel", "KString", "").add_string("Phong");
        fbx_property(props, "DiffuseColor", "Color", "", "A").add_double(c[0]).add_double(c[1]).add_double(c[2]);
        fbx_property(props, "DiffuseFactor", "Number", "", "A").add_double(1.0);
        fbx_property(props, "TransparencyFactor", "Number", "", "A").add_double(1.0 - c[3]);
        fbx_property(props, "Opacity", "Number", "", "A").add_double(c[3]);
        if (!part.texture.empty()) add_texture(id, part.texture);
        return id;
    }

private:
    // The base colour texture, by the file name the character's file gave: a Texture on the
    // material's DiffuseColor and the Video (the image file) it shows, as Blender writes them.
    void add_texture(std::int64_t material, const std::string& file) {
        const std::string stem = std::filesystem::path(file).stem().string();
        const std::int64_t texture = scene_.id(), video = scene_.id();
        FbxNode& v = scene_.add_object(kVideo);
        v.add_int64(video).add_string(fbx_name_class(stem, "Video")).add_string("Clip");
        v.add_child("Type").add_string("Clip");
        fbx_property(v.add_child("Properties70"), "Path", "KString", "XRefUrl").add_string(file);
        v.add_child("UseMipMap").add_int32(0);
        v.add_child("Filename").add_string(file);
        v.add_child("RelativeFilename").add_string(file);
        FbxNode& t = scene_.add_object(kTexture);
        t.add_int64(texture).add_string(fbx_name_class(stem, "Texture")).add_string("");
        t.add_child("Type").add_string("TextureVideoClip");
        t.add_child("Version").add_int32(kTextureVersion);
        t.add_child("TextureName").add_string(fbx_name_class(stem, "Texture"));
        FbxNode& props = t.add_child("Properties70");
        fbx_property(props, "UVSet", "KString", "").add_string("UVMap");
        fbx_property(props, "UseMaterial", "bool", "").add_int32(1);
        t.add_child("Media").add_string(fbx_name_class(stem, "Video"));
        t.add_child("FileName").add_string(file);
        t.add_child("RelativeFilename").add_string(file);
        scene_.connect(video, texture);
        scene_.connect_property(texture, material, "DiffuseColor");
    }

    FbxScene& scene_;
    std::map<std::string, std::int64_t> ids_;
};

// A mesh's control points, triangles and per-polygon-vertex data, built from its packed parts.
struct MeshData {
    std::vector<double> vertices;                // control points, x y z, cm
    std::vector<std::int32_t> polygon_vertices;  // three per triangle, the last one as ~index
    std::vector<double> normals;                 // per polygon vertex, x y z
    std::vector<std::int32_t> polygon_materials; // per triangle, index into the model's materials
    std::vector<double> uvs;                     // distinct UVs, u v each (empty: the mesh has none)
    std::vector<std::int32_t> uv_index;          // per polygon vertex, into uvs
    std::map<int, std::vector<std::pair<std::int32_t, double>>> influences;  // joint -> (control point, weight)
};

MeshData build_mesh_data(const MeshGroup& group, const CharacterMesh& mesh, const Skeleton& skeleton,
                         const std::vector<std::int64_t>& material_of_part, std::vector<std::int64_t>& model_materials) {
    MeshData out;
    // A vertex is its position and its influences: same bytes, same control point. UVs belong
    // to polygon corners (a seam keeps its two UVs on one control point).
    std::unordered_map<std::string, std::int32_t> control_point, uv_of;
    bool any_uvs = false;
    for (const CharacterMeshPart* part : group.parts) any_uvs = any_uvs || !part->uvs.empty();
    for (std::size_t p = 0; p < group.parts.size(); ++p) {
        const BodyMesh packed = pack_character_part(mesh, *group.parts[p], skeleton);
        auto slot = std::find(model_materials.begin(), model_materials.end(), material_of_part[p]);
        if (slot == model_materials.end()) slot = model_materials.insert(model_materials.end(), material_of_part[p]);
        const auto material = static_cast<std::int32_t>(slot - model_materials.begin());

        std::vector<std::int32_t> index_of(packed.positions.size());
        for (std::size_t v = 0; v < packed.positions.size(); ++v) {
            std::string key(reinterpret_cast<const char*>(packed.positions[v].data()), sizeof(float) * 3);
            key.append(reinterpret_cast<const char*>(packed.joints[v].data()), sizeof(std::uint16_t) * 4);
            key.append(reinterpret_cast<const char*>(packed.weights[v].data()), sizeof(float) * 4);
            const auto [it, added] = control_point.emplace(key, static_cast<std::int32_t>(control_point.size()));
            index_of[v] = it->second;
            if (!added) continue;
            for (int k = 0; k < 3; ++k) out.vertices.push_back(kCentimetresPerMetre * packed.positions[v][k]);
            for (int k = 0; k < 4; ++k)
                if (packed.weights[v][k] > 0) out.influences[packed.joints[v][k]].push_back({it->second, packed.weights[v][k]});
        }
        if (out.vertices.size() / 3 > 0x7fffffffu / 2) throw Error("character mesh '" + group.name + "' has too many vertices for FBX");
        for (std::size_t t = 0; t + 2 < packed.indices.size(); t += 3) {
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = packed.indices[t + k];
                out.polygon_vertices.push_back(k == 2 ? ~index_of[v] : index_of[v]);  // ~: the polygon's last vertex
                for (int c = 0; c < 3; ++c) out.normals.push_back(packed.normals[v][c]);
                if (any_uvs) {
                    const CharacterMeshPart& part = *group.parts[p];
                    const Eigen::Vector2f uv = part.uvs.empty() ? Eigen::Vector2f::Zero() : part.uvs[v];
                    const std::string key(reinterpret_cast<const char*>(uv.data()), sizeof(float) * 2);
                    const auto [it, added] = uv_of.emplace(key, static_cast<std::int32_t>(uv_of.size()));
                    if (added) out.uvs.insert(out.uvs.end(), {uv.x(), uv.y()});
                    out.uv_index.push_back(it->second);
                }
            }
            out.polygon_materials.push_back(material);
        }
    }
    return out;
}

void add_layer_element_header(FbxNode& element, const std::string& mapping, const std::string& reference) {
    element.add_child("Version").add_int32(kLayerElementVersion);
    element.add_child("Name").add_string("");
    element.add_child("MappingInformationType").add_string(mapping);
    element.add_child("ReferenceInformationType").add_string(reference);
}

std::int64_t add_geometry(FbxScene& s, const std::string& name, const MeshData& data, bool one_material) {
    const std::int64_t id = s.id();
    FbxNode& g = s.add_object(kGeometry);
    g.add_int64(id).add_string(fbx_name_class(name, "Geometry")).add_string("Mesh");
    g.add_child("GeometryVersion").add_int32(kGeometryVersion);
    g.add_child("Vertices").add_double_array(data.vertices);
    g.add_child("PolygonVertexIndex").add_int32_array(data.polygon_vertices);
    FbxNode& normals = g.add_child("LayerElementNormal");
    normals.add_int32(0);
    add_layer_element_header(normals, "ByPolygonVertex", "Direct");
    normals.add_child("Normals").add_double_array(data.normals);
    if (!data.uvs.empty()) {
        FbxNode& uv = g.add_child("LayerElementUV");
        uv.add_int32(0);
        uv.add_child("Version").add_int32(kLayerElementVersion);
        uv.add_child("Name").add_string("UVMap");
        uv.add_child("MappingInformationType").add_string("ByPolygonVertex");
        uv.add_child("ReferenceInformationType").add_string("IndexToDirect");
        uv.add_child("UV").add_double_array(data.uvs);
        uv.add_child("UVIndex").add_int32_array(data.uv_index);
    }
    FbxNode& materials = g.add_child("LayerElementMaterial");
    materials.add_int32(0);
    // IndexToDirect even by polygon, as Autodesk's tools and Blender write it.
    add_layer_element_header(materials, one_material ? "AllSame" : "ByPolygon", "IndexToDirect");
    materials.add_child("Materials").add_int32_array(one_material ? std::vector<std::int32_t>{0} : data.polygon_materials);
    FbxNode& layer = g.add_child("Layer");
    layer.add_int32(0);
    layer.add_child("Version").add_int32(kLayerVersion);
    for (const char* type : {"LayerElementNormal", "LayerElementUV", "LayerElementMaterial"}) {
        if (data.uvs.empty() && std::string(type) == "LayerElementUV") continue;
        FbxNode& e = layer.add_child("LayerElement");
        e.add_child("Type").add_string(type);
        e.add_child("TypedIndex").add_int32(0);
    }
    return id;
}

std::int64_t add_mesh_model(FbxScene& s, const std::string& name) {
    const std::int64_t id = s.id();
    FbxNode& m = s.add_object(kModel);
    m.add_int64(id).add_string(fbx_name_class(name, "Model")).add_string("Mesh");
    m.add_child("Version").add_int32(kFbxModelVersion);
    FbxNode& props = m.add_child("Properties70");
    // Control points are in world space at the bind pose: the model sits at the origin.
    fbx_vector_property(props, "Lcl Translation", Eigen::Vector3d::Zero(), "A");
    fbx_vector_property(props, "Lcl Rotation", Eigen::Vector3d::Zero(), "A");
    fbx_vector_property(props, "Lcl Scaling", Eigen::Vector3d::Ones(), "A");
    fbx_property(props, "DefaultAttributeIndex", "int", "Integer").add_int32(0);
    fbx_property(props, "InheritType", "enum", "").add_int32(1);
    m.add_child("MultiLayer").add_int32(0);
    m.add_child("MultiTake").add_int32(0);
    m.add_child("Shading").add_bool(true);
    m.add_child("Culling").add_string("CullingOff");
    s.connect(id, 0);
    return id;
}

// The Skin of one geometry and a Cluster per joint that weighs it. Transform is stored in the
// joint's space (bind world of the joint inverted, times the mesh's, which is the identity),
// TransformLink is the joint's bind world, as Blender's exporter writes them.
void add_skin(FbxScene& s, std::int64_t geometry, const std::string& name, const MeshData& data,
              const Skeleton& skeleton, const std::vector<Eigen::Isometry3d>& bind,
              const std::vector<std::int64_t>& joint_models) {
    const std::int64_t skin = s.id();
    FbxNode& d = s.add_object(kDeformer);
    d.add_int64(skin).add_string(fbx_name_class(name, "Deformer")).add_string("Skin");
    d.add_child("Version").add_int32(kSkinVersion);
    d.add_child("Link_DeformAcuracy").add_double(50.0);
    s.connect(skin, geometry);
    for (const auto& [joint, weighted] : data.influences) {
        std::vector<std::int32_t> indexes;
        std::vector<double> weights;
        for (const auto& [point, weight] : weighted) {
            indexes.push_back(point);
            weights.push_back(weight);
        }
        const std::int64_t cluster = s.id();
        FbxNode& c = s.add_object(kDeformer);
        c.add_int64(cluster).add_string(fbx_name_class(skeleton.joints[joint].name, "SubDeformer")).add_string("Cluster");
        c.add_child("Version").add_int32(kClusterVersion);
        c.add_child("UserData").add_string("").add_string("");
        c.add_child("Indexes").add_int32_array(indexes);
        c.add_child("Weights").add_double_array(weights);
        c.add_child("Transform").add_double_array(fbx_matrix(bind[joint].inverse()));
        c.add_child("TransformLink").add_double_array(fbx_matrix(bind[joint]));
        s.connect(cluster, skin);
        s.connect(joint_models[joint], cluster);
    }
}

void add_bind_pose(FbxScene& s, const std::vector<std::int64_t>& mesh_models, const std::vector<Eigen::Isometry3d>& bind,
                   const std::vector<std::int64_t>& joint_models) {
    FbxNode& pose = s.add_object(kPose);
    pose.add_int64(s.id()).add_string(fbx_name_class("BindPose", "Pose")).add_string("BindPose");
    pose.add_child("Type").add_string("BindPose");
    pose.add_child("Version").add_int32(kPoseVersion);
    pose.add_child("NbPoseNodes").add_int32(static_cast<std::int32_t>(mesh_models.size() + joint_models.size()));
    auto node = [&](std::int64_t id, const Eigen::Isometry3d& world) {
        FbxNode& n = pose.add_child("PoseNode");
        n.add_child("Node").add_int64(id);
        n.add_child("Matrix").add_double_array(fbx_matrix(world));
    };
    for (std::int64_t m : mesh_models) node(m, Eigen::Isometry3d::Identity());
    for (std::size_t j = 0; j < joint_models.size(); ++j) node(joint_models[j], bind[j]);
}

}  // namespace

void add_fbx_character(FbxScene& scene, const CharacterMesh& mesh, const Skeleton& skeleton,
                       const std::vector<std::int64_t>& joint_models) {
    if (joint_models.size() != static_cast<std::size_t>(skeleton.joint_count()))
        throw Error("FBX character: " + std::to_string(joint_models.size()) + " joint models for " +
                    std::to_string(skeleton.joint_count()) + " joints");
    const std::vector<Eigen::Isometry3d> bind = skeleton_bind_world(skeleton, &mesh);
    Materials materials(scene);
    std::vector<std::int64_t> mesh_models;
    for (const MeshGroup& group : group_by_name(mesh)) {
        std::vector<std::int64_t> material_of_part;
        for (const CharacterMeshPart* part : group.parts) material_of_part.push_back(materials.id_of(*part));
        std::vector<std::int64_t> model_materials;
        const MeshData data = build_mesh_data(group, mesh, skeleton, material_of_part, model_materials);
        const std::int64_t model = add_mesh_model(scene, group.name);
        const std::int64_t geometry = add_geometry(scene, group.name, data, model_materials.size() == 1);
        scene.connect(geometry, model);
        for (std::int64_t m : model_materials) scene.connect(m, model);  // the order is the material index
        add_skin(scene, geometry, group.name, data, skeleton, bind, joint_models);
        mesh_models.push_back(model);
    }
    if (!mesh_models.empty()) add_bind_pose(scene, mesh_models, bind, joint_models);
}

}  // namespace huecap::export_detail
