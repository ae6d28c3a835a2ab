// The FBX writer with a user's character mesh (what `--onto RIG -o take.fbx` writes): the
// records read back by Blender's own parser (fbx2json.py), the file read by assimp, and Blender's
// importer on the Blender-made A-pose character through the real CLI (its vertex count,
// materials, weights and rest surface against Blender's reading of the character itself; joints
// against huecap's forward kinematics; the mesh as Blender deforms it against linear blend
// skinning computed here). One Blender process.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>
#include <map>
#include <set>

#include "character_checks.hpp"
#include "character_fixtures.hpp"
#include "clip_fixtures.hpp"
#include "fbx_inspect.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "import/blender_rigs.hpp"
#include "support/blender_joints.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::farthest_from;
using test::same_weights;

// The tube character of the glTF tests with every vertex of its first part stored twice (the
// second half of its triangles use the copies), as a reader that splits vertices by face gives
// them: the writer must weld them back into one control point each. The first part has UVs
// (around and along each tube; the copies a different u, as across a seam) and a texture, the
// second neither.
CharacterMesh make_split_tube_character(const Skeleton& skeleton) {
    CharacterMesh mesh = test::make_tube_character(skeleton);
    CharacterMeshPart& part = mesh.parts[0];
    const auto n = static_cast<std::uint32_t>(part.positions.size());
    for (std::uint32_t v = 0; v < n; ++v) part.uvs.emplace_back((v % 6) / 6.0f, ((v / 6) % 4) / 3.0f);
    part.texture = "textures/shirt.png";
    for (std::uint32_t v = 0; v < n; ++v) {
        part.positions.push_back(part.positions[v]);
        part.normals.push_back(part.normals[v]);
        part.influences.push_back(part.influences[v]);
        part.uvs.emplace_back(part.uvs[v].x() + 0.5f, part.uvs[v].y());
    }
    for (std::size_t i = part.indices.size() / 2; i < part.indices.size(); ++i) part.indices[i] += n;
    return mesh;
}

std::string object_name(const json& record) {
    const std::string full = record[1][1];
    return full.substr(0, std::min(full.find('\0'), full.find("::")));
}

struct FileMesh {
    std::string name;
    std::vector<Eigen::Vector3d> points;  // control points, metres
    std::vector<std::int32_t> polygon_vertices;
    std::size_t normal_values = 0;
    std::string material_mapping;
    std::vector<std::int32_t> polygon_materials;
    std::vector<std::string> materials;                 // connected to the model, in order
    std::vector<std::map<std::string, double>> weights;  // per control point, joint -> weight
    std::map<std::string, Eigen::Matrix4d> transform, transform_link;
    std::vector<Eigen::Vector2d> corner_uvs;  // per polygon vertex; empty without a UV layer
};

struct FileCharacter {
    std::vector<FileMesh> meshes;
    std::map<std::string, Eigen::Vector3d> material_colour;
    std::map<std::string, std::string> material_texture;  // material -> its DiffuseColor texture's FileName
    int pose_nodes = -1, skins = 0;
};

Eigen::Matrix4d matrix_of(const json& values) {
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = values.at(i).get<double>();
    return m;
}

// The character's records, followed through the connections as an importer follows them.
FileCharacter read_character_records(const fs::path& file) {
    FileCharacter out;
    const json top = test::fbx_records(file);
    const json objects = test::fbx_first(top, "Objects")[3];
    const json connections = test::fbx_first(top, "Connections")[3];
    std::map<std::int64_t, json> by_id;
    for (const auto& o : objects)
        if (!o[1].empty() && o[1][0].is_number()) by_id[o[1][0].get<std::int64_t>()] = o;
    std::multimap<std::int64_t, std::int64_t> children;  // parent -> children, in file order
    for (const auto& c : test::fbx_find(connections, "C")) children.emplace(c[1][2].get<std::int64_t>(), c[1][1].get<std::int64_t>());
    auto children_of = [&](std::int64_t parent, const std::string& record, const std::string& kind) {
        std::vector<json> found;
        for (auto [it, end] = children.equal_range(parent); it != end; ++it) {
            const auto o = by_id.find(it->second);
            if (o != by_id.end() && o->second[0] == record && (kind.empty() || o->second[1][2] == kind)) found.push_back(o->second);
        }
        return found;
    };
    for (const auto& m : test::fbx_find(objects, "Material")) {
        const json props = test::fbx_first(m[3], "Properties70");
        for (const auto& p : props[3])
            if (p[1][0] == "DiffuseColor") out.material_colour[object_name(m)] = Eigen::Vector3d(p[1][4].get<double>(), p[1][5].get<double>(), p[1][6].get<double>());
        for (const auto& c : test::fbx_find(connections, "C")) {
            if (c[1][0] != "OP" || c[1][2] != m[1][0] || c[1][3] != "DiffuseColor") continue;
            const json& texture = by_id.at(c[1][1].get<std::int64_t>());
            EXPECT_EQ(texture[0], "Texture");
            out.material_texture[object_name(m)] = test::fbx_first(texture[3], "FileName")[1][0];
            int videos = 0;
            for (auto [it, end] = children.equal_range(texture[1][0].get<std::int64_t>()); it != end; ++it)
                if (by_id.at(it->second)[0] == "Video") {
                    ++videos;
                    EXPECT_EQ(test::fbx_first(by_id.at(it->second)[3], "RelativeFilename")[1][0], out.material_texture[object_name(m)]);
                }
            EXPECT_EQ(videos, 1) << "the texture's image";
        }
    }
    for (const auto& pose : test::fbx_find(objects, "Pose")) out.pose_nodes = test::fbx_first(pose[3], "NbPoseNodes")[1][0];
    for (const auto& model : test::fbx_find(objects, "Model")) {
        if (model[1][2] != "Mesh") continue;
        FileMesh mesh;
        mesh.name = object_name(model);
        const std::int64_t model_id = model[1][0];
        for (const auto& m : children_of(model_id, "Material", "")) mesh.materials.push_back(object_name(m));
        const auto geometries = children_of(model_id, "Geometry", "Mesh");
        EXPECT_EQ(geometries.size(), 1u) << mesh.name;
        if (geometries.empty()) continue;
        const json& g = geometries[0];
        const auto v = test::fbx_first(g[3], "Vertices")[1][0].get<std::vector<double>>();
        for (std::size_t i = 0; i + 2 < v.size(); i += 3) mesh.points.push_back(Eigen::Vector3d(v[i], v[i + 1], v[i + 2]) / 100.0);
        mesh.polygon_vertices = test::fbx_first(g[3], "PolygonVertexIndex")[1][0].get<std::vector<std::int32_t>>();
        const json normals = test::fbx_first(g[3], "LayerElementNormal");
        EXPECT_EQ(test::fbx_first(normals[3], "MappingInformationType")[1][0], "ByPolygonVertex");
        mesh.normal_values = test::fbx_first(normals[3], "Normals")[1][0].size();
        const json materials = test::fbx_first(g[3], "LayerElementMaterial");
        mesh.material_mapping = test::fbx_first(materials[3], "MappingInformationType")[1][0];
        mesh.polygon_materials = test::fbx_first(materials[3], "Materials")[1][0].get<std::vector<std::int32_t>>();
        for (const auto& uv : test::fbx_find(g[3], "LayerElementUV")) {
            EXPECT_EQ(test::fbx_first(uv[3], "MappingInformationType")[1][0], "ByPolygonVertex");
            const auto values = test::fbx_first(uv[3], "UV")[1][0].get<std::vector<double>>();
            for (const std::size_t k : test::fbx_first(uv[3], "UVIndex")[1][0].get<std::vector<std::size_t>>())
                mesh.corner_uvs.emplace_back(values.at(2 * k), values.at(2 * k + 1));
        }
        mesh.weights.resize(mesh.points.size());
        const auto skins = children_of(g[1][0].get<std::int64_t>(), "Deformer", "Skin");
        out.skins += static_cast<int>(skins.size());
        for (const auto& skin : skins)
            for (const auto& cluster : children_of(skin[1][0].get<std::int64_t>(), "Deformer", "Cluster")) {
                const auto bones = children_of(cluster[1][0].get<std::int64_t>(), "Model", "LimbNode");
                EXPECT_EQ(bones.size(), 1u) << "cluster " << object_name(cluster);
                if (bones.empty()) continue;
                const std::string joint = object_name(bones[0]);
                const auto idx = test::fbx_first(cluster[3], "Indexes")[1][0].get<std::vector<std::int32_t>>();
                const auto w = test::fbx_first(cluster[3], "Weights")[1][0].get<std::vector<double>>();
                EXPECT_EQ(idx.size(), w.size());
                for (std::size_t i = 0; i < idx.size() && i < w.size(); ++i) mesh.weights.at(idx[i])[joint] += w[i];
                mesh.transform[joint] = matrix_of(test::fbx_first(cluster[3], "Transform")[1][0]);
                mesh.transform_link[joint] = matrix_of(test::fbx_first(cluster[3], "TransformLink")[1][0]);
            }
        out.meshes.push_back(std::move(mesh));
    }
    return out;
}

// Control points at `p` (to float precision).
std::vector<int> points_at(const FileMesh& mesh, const Eigen::Vector3d& p) {
    std::vector<int> out;
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if ((mesh.points[i] - p).norm() < 1e-9) out.push_back(static_cast<int>(i));
    return out;
}

TEST(FbxCharacter, RecordsHoldMeshesMaterialsSkinAndBindPose) {
    if (!test::have_fbx2json()) GTEST_SKIP() << "Blender's io_scene_fbx (Debian package 'blender') is absent: FBX record checks skipped";
    const fs::path dir = test::scratch_dir("fbx_character_records");
    const Clip clip = test::make_mixed_clip(12);
    CharacterMesh mesh = make_split_tube_character(clip.skeleton);
    // A bind pose with a turned joint: its cluster must carry that pose, not the rest.
    const auto spine = std::find(mesh.joint_names.begin(), mesh.joint_names.end(), "Spine") - mesh.joint_names.begin();
    mesh.bind_world[spine].linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    FbxWriteOptions o;
    o.character = &mesh;
    write_fbx(clip, dir / "tube.fbx", o);
    const FileCharacter f = read_character_records(dir / "tube.fbx");

    ASSERT_EQ(f.meshes.size(), 2u);
    EXPECT_EQ(f.skins, 2);
    EXPECT_EQ(f.pose_nodes, 2 + clip.joint_count());
    EXPECT_EQ(f.material_colour.size(), 2u);
    EXPECT_EQ(f.material_texture, (std::map<std::string, std::string>{{"Shirt", "textures/shirt.png"}}));
    for (std::size_t i = 0; i < 2; ++i) {
        const CharacterMeshPart& part = mesh.parts[i];
        const FileMesh& m = f.meshes[i];
        SCOPED_TRACE(part.name);
        EXPECT_EQ(m.name, part.name);
        EXPECT_EQ(m.materials, std::vector<std::string>{part.material});
        ASSERT_TRUE(f.material_colour.count(part.material));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.material_colour.at(part.material)[c], part.base_colour[c], 1e-7);
        EXPECT_EQ(m.material_mapping, "AllSame");
        // Triangles, the last vertex of each stored as ~index.
        ASSERT_EQ(m.polygon_vertices.size(), part.indices.size());
        for (std::size_t k = 0; k < m.polygon_vertices.size(); ++k) EXPECT_EQ(m.polygon_vertices[k] < 0, k % 3 == 2) << k;
        EXPECT_EQ(m.normal_values, 3 * part.indices.size());
        // UVs by polygon corner, each the UV of the corner's vertex; none for the part without.
        ASSERT_EQ(m.corner_uvs.size(), part.uvs.empty() ? 0 : part.indices.size());
        for (std::size_t k = 0; k < m.corner_uvs.size(); ++k)
            EXPECT_LT((m.corner_uvs[k] - part.uvs[part.indices[k]].cast<double>()).norm(), 1e-7) << "corner " << k;
        // The split first part is welded back: one control point per distinct vertex.
        const std::size_t distinct = i == 0 ? part.positions.size() / 2 : part.positions.size();
        EXPECT_EQ(m.points.size(), distinct);
        // Every vertex has a control point at its place, weighted as the writer packs it (the
        // four strongest, renormalised); polygon corners name the control point of their vertex.
        for (std::size_t v = 0; v < part.positions.size(); ++v) {
            const auto at = points_at(m, part.positions[v].cast<double>());
            ASSERT_EQ(at.size(), 1u) << "vertex " << v;
            EXPECT_TRUE(same_weights(m.weights[at[0]], test::expected_weights(mesh, part.influences[v]), 1e-6)) << "vertex " << v;
        }
        for (std::size_t k = 0; k < part.indices.size(); ++k) {
            const std::int32_t stored = m.polygon_vertices[k] < 0 ? ~m.polygon_vertices[k] : m.polygon_vertices[k];
            ASSERT_LT(stored, static_cast<std::int32_t>(m.points.size()));
            EXPECT_LT((m.points[stored] - part.positions[part.indices[k]].cast<double>()).norm(), 1e-9) << "corner " << k;
        }
        // Transform is the inverse of TransformLink (the mesh sits at the origin); TransformLink
        // is the joint's bind pose, in centimetres.
        for (const auto& [joint, link] : m.transform_link) {
            EXPECT_LT((m.transform.at(joint) * link - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-9) << joint;
            const auto k = std::find(mesh.joint_names.begin(), mesh.joint_names.end(), joint) - mesh.joint_names.begin();
            Eigen::Matrix4d want = mesh.bind_world[k].matrix();
            want.block<3, 1>(0, 3) *= 100.0;
            EXPECT_LT((link - want).cwiseAbs().maxCoeff(), 1e-9) << joint;
        }
    }
    EXPECT_TRUE(f.meshes[0].transform_link.count("Spine") || f.meshes[1].transform_link.count("Spine"));

    // Parts sharing a name (one mesh split by material): one mesh, a material per polygon.
    mesh.parts[1].name = mesh.parts[0].name;
    write_fbx(clip, dir / "one_mesh.fbx", o);
    const FileCharacter one = read_character_records(dir / "one_mesh.fbx");
    ASSERT_EQ(one.meshes.size(), 1u);
    const FileMesh& m = one.meshes[0];
    EXPECT_EQ(m.materials, (std::vector<std::string>{"Shirt", "Skin"}));
    EXPECT_EQ(m.material_mapping, "ByPolygon");
    const std::size_t first = mesh.parts[0].indices.size() / 3, second = mesh.parts[1].indices.size() / 3;
    ASSERT_EQ(m.polygon_materials.size(), first + second);
    for (std::size_t t = 0; t < m.polygon_materials.size(); ++t) EXPECT_EQ(m.polygon_materials[t], t < first ? 0 : 1) << t;
    EXPECT_EQ(m.points.size(), mesh.parts[0].positions.size() / 2 + mesh.parts[1].positions.size());
    ASSERT_EQ(m.corner_uvs.size(), 3 * (first + second)) << "a part without UVs gets (0, 0) in a mesh with them";
    for (std::size_t k = 3 * first; k < m.corner_uvs.size(); ++k) EXPECT_EQ(m.corner_uvs[k], Eigen::Vector2d::Zero());
}

TEST(FbxCharacter, BadMeshesAreRefusedWithoutLeavingAFile) {
    const Clip clip = test::make_mixed_clip(4);
    const fs::path dir = test::scratch_dir("fbx_character_bad");
    test::expect_broken_characters_refused(test::make_tube_character(clip.skeleton), dir, [&](const CharacterMesh& mesh) {
        FbxWriteOptions o;
        o.character = &mesh;
        write_fbx(clip, dir / "bad.fbx", o);
    });
}

TEST(FbxCharacterExternal, AssimpReadsMeshesBonesAndWeights) {
    const fs::path dir = test::scratch_dir("fbx_character_assimp");
    const Clip clip = test::make_mixed_clip(24);
    const CharacterMesh mesh = make_split_tube_character(clip.skeleton);
    FbxWriteOptions o;
    o.character = &mesh;
    write_fbx(clip, dir / "tube.fbx", o);
    const test::AssimpCharacter a = test::read_character_with_assimp(dir / "tube.fbx");
    ASSERT_EQ(a.meshes, 2);
    // assimp makes a vertex of every polygon corner.
    for (int i = 0; i < 2; ++i) EXPECT_EQ(a.mesh_vertices[i], static_cast<int>(mesh.parts[i].indices.size())) << mesh.parts[i].name;
    EXPECT_TRUE(a.every_mesh_has_normals);
    EXPECT_EQ(a.unweighted_vertices, 0);
    EXPECT_LT(a.worst_weight_sum_error, 1e-6);
    EXPECT_EQ(a.materials, (std::set<std::string>{"Shirt", "Skin"}));
    for (const auto& b : a.bone_names) EXPECT_GE(clip.skeleton.find(b), 0) << b;
    EXPECT_GE(a.bone_names.size(), 8u);
    EXPECT_EQ(a.animations, 1);
}

// `huecap solve --onto character.fbx -o take.fbx`: the solved take on the character, with its
// mesh, as assimp reads it back (the solve writes through the same writer as convert).
TEST(FbxCharacterExternal, SolveOntoTheCharacterWritesItsMesh) {
    HUECAP_REQUIRE_DATA(c3d, "c3d/cmu_85_02.c3d");
    std::string why;
    const auto rigs = test::make_blender_rigs("character", why);
    if (!rigs) GTEST_SKIP() << why;
    const fs::path dir = test::scratch_dir("fbx_character_solve");
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " solve " +
                                     test::shell_quote(c3d.string()) + " --markerset cmu41 --quiet -o " +
                                     test::shell_quote((dir / "solved.fbx").string()) + " --onto " +
                                     test::shell_quote((*rigs / "character.fbx").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile((dir / "solved.fbx").string(), aiProcess_ValidateDataStructure);
    ASSERT_NE(scene, nullptr) << importer.GetErrorString();
    std::set<std::string> materials;
    int vertices = 0, weighted_bones = 0;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
        const aiMesh& m = *scene->mMeshes[i];
        vertices += static_cast<int>(m.mNumVertices);
        std::vector<double> sum(m.mNumVertices, 0.0);
        for (unsigned b = 0; b < m.mNumBones; ++b) {
            weighted_bones += m.mBones[b]->mNumWeights > 0 ? 1 : 0;
            EXPECT_EQ(std::string(m.mBones[b]->mName.C_Str()).rfind("mixamorig:", 0), 0u) << m.mBones[b]->mName.C_Str();
            for (unsigned w = 0; w < m.mBones[b]->mNumWeights; ++w) sum.at(m.mBones[b]->mWeights[w].mVertexId) += m.mBones[b]->mWeights[w].mWeight;
        }
        for (double s : sum) EXPECT_NEAR(s, 1.0, 1e-6);
        aiString name;
        if (scene->mMaterials[m.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) materials.insert(name.C_Str());
    }
    EXPECT_EQ(materials, (std::set<std::string>{"Skin", "Shirt", "Trousers"}));
    EXPECT_GT(vertices, 0);
    EXPECT_GE(weighted_bones, 20);
    ASSERT_EQ(scene->mNumAnimations, 1u);
    EXPECT_GT(scene->mAnimations[0]->mChannels[0]->mNumRotationKeys, 100u) << "the take's frames";
}

// --- Blender, through the CLI ------------------------------------------------------------------

Eigen::Vector3d from_blender(const json& p) { return {p[0].get<double>(), p[2].get<double>(), -p[1].get<double>()}; }

// Every mesh object of a Blender report, one after the other.
struct BlenderMesh {
    std::vector<std::string> names;  // per mesh object
    std::vector<std::vector<Eigen::Vector2d>> loop_uvs;  // per mesh object, its first UV layer by loop
    std::vector<std::size_t> first;  // its first vertex in `rest`
    std::vector<Eigen::Vector3d> rest;
    std::vector<std::map<std::string, double>> weights;
    std::map<std::string, std::vector<double>> materials;  // name -> colour
    std::map<std::string, std::string> textures;           // material name -> image file name
    int polygons = 0;
    std::set<std::string> armatures;
};

BlenderMesh blender_mesh(const json& report) {
    BlenderMesh out;
    for (const auto& m : report.at("meshes")) {
        out.names.push_back(m["name"]);
        out.first.push_back(out.rest.size());
        for (const auto& p : m["vertices"]) out.rest.push_back(from_blender(p));
        for (const auto& w : m["weights"]) out.weights.push_back(w.get<std::map<std::string, double>>());
        for (const auto& mat : m["materials"]) {
            out.materials[mat["name"]] = mat["colour"].get<std::vector<double>>();
            if (mat.contains("texture") && mat["texture"].is_string()) out.textures[mat["name"]] = mat["texture"];
        }
        out.polygons += m["polygons"].get<int>();
        out.loop_uvs.emplace_back();
        for (const auto& uv : m["uvs"]) out.loop_uvs.back().emplace_back(uv[0].get<double>(), uv[1].get<double>());
        if (!m["armature"].is_null()) out.armatures.insert(m["armature"].get<std::string>());
    }
    EXPECT_FALSE(out.rest.empty()) << "no mesh in " << report["input"];
    return out;
}

// Linear blend skinning computed here: each vertex of Blender's mesh (its rest place and its
// weights) moved by huecap's forward kinematics of `clip`, relative to the bind pose `bind`;
// the largest distance to where Blender's armature put it, over the report's frames.
double worst_deformation_error(const json& report, const BlenderMesh& mesh, const Clip& clip,
                               const std::vector<Eigen::Isometry3d>& bind) {
    double worst = 0;
    std::vector<Eigen::Isometry3d> world;
    for (const auto& frame : report["frames"]) {
        world_transforms(clip, frame["frame"].get<int>(), world);
        for (std::size_t m = 0; m < mesh.names.size(); ++m) {
            const auto& deformed = frame.at("deformed").at(mesh.names[m]);
            const std::size_t end = m + 1 < mesh.first.size() ? mesh.first[m + 1] : mesh.rest.size();
            EXPECT_EQ(deformed.size(), end - mesh.first[m]) << mesh.names[m];
            for (std::size_t v = mesh.first[m]; v < end && v - mesh.first[m] < deformed.size(); ++v) {
                Eigen::Vector3d expected = Eigen::Vector3d::Zero();
                double sum = 0;
                for (const auto& [joint, w] : mesh.weights[v]) {
                    const int j = clip.skeleton.find(joint);
                    if (j < 0) continue;
                    expected += w * (world[j] * (bind[j].inverse() * mesh.rest[v]));
                    sum += w;
                }
                worst = std::max(worst, (expected / sum - from_blender(deformed[v - mesh.first[m]])).norm());
            }
        }
    }
    return worst;
}

TEST(FbxCharacterExternal, BlenderReimportsTheCharacterWithTheCmuWalk) {
    HUECAP_REQUIRE_BLENDER("Blender FBX character checks");
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    std::string why;
    const auto rigs = test::make_blender_rigs("character", why);
    if (!rigs) GTEST_SKIP() << why;
    const fs::path dir = test::scratch_dir("fbx_character_blender");
    const fs::path character = *rigs / "character.fbx";
    // The walk onto the character, as FBX, and as BVH for huecap's own forward kinematics.
    for (const char* out : {"walk.fbx", "walk.bvh"}) {
        const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                         test::shell_quote(bvh.string()) + " " + test::shell_quote((dir / out).string()) +
                                         " --input-units cmu --onto " + test::shell_quote(character.string()));
        ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    const Clip walk = read_bvh(dir / "walk.bvh");
    // The tube character with a turned bind joint, written by the library.
    const Clip mixed = test::make_mixed_clip(walk.frame_count());  // sampled at the walk's frames
    CharacterMesh tube = make_split_tube_character(mixed.skeleton);
    const auto spine = std::find(tube.joint_names.begin(), tube.joint_names.end(), "Spine") - tube.joint_names.begin();
    tube.bind_world[spine].linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
    FbxWriteOptions o;
    o.character = &tube;
    write_fbx(mixed, dir / "tube.fbx", o);

    const std::vector<int> walk_frames{0, 400, walk.frame_count() - 1};
    const auto reports = test::blender_reports({character, dir / "walk.fbx", dir / "tube.fbx"}, walk_frames, true);
    ASSERT_EQ(reports.size(), 3u);
    const BlenderMesh source = blender_mesh(reports[0]), ours = blender_mesh(reports[1]);
    ASSERT_FALSE(source.rest.empty());

    // The character as Blender reads its own file, against huecap's FBX of it.
    EXPECT_EQ(ours.rest.size(), source.rest.size()) << "vertices";
    EXPECT_EQ(ours.materials, source.materials) << "material names and colours";
    EXPECT_EQ(ours.names.size(), 1u) << "one mesh, as the character";
    EXPECT_EQ(ours.armatures.size(), 1u) << "the mesh is deformed by the armature";
    const double ours_to_source = farthest_from(ours.rest, source.rest), source_to_ours = farthest_from(source.rest, ours.rest);
    EXPECT_LT(ours_to_source, 1e-5) << "metres from our rest vertices to the character's";
    EXPECT_LT(source_to_ours, 1e-5) << "metres from the character's rest vertices to ours";
    int weights_matched = 0;
    for (std::size_t v = 0; v < source.rest.size(); ++v)
        for (std::size_t u = 0; u < ours.rest.size(); ++u)
            if ((ours.rest[u] - source.rest[v]).norm() < 1e-5 && same_weights(ours.weights[u], source.weights[v], 1e-5)) {
                ++weights_matched;
                break;
            }
    EXPECT_EQ(weights_matched, static_cast<int>(source.rest.size())) << "vertices with the character's own weights";
    const test::BlenderMatch joints = test::compare_with_blender(reports[1], walk, walk_frames, 1.0, true);
    const double walk_skin = worst_deformation_error(reports[1], ours, walk, skeleton_bind_world(walk.skeleton, nullptr));
    EXPECT_LT(walk_skin, 1e-3) << "metres between Blender's skinned walk and huecap's";
    std::printf("[ blender  ] walk.fbx: %zu vertices (the character: %zu), %zu materials, rest surface within %.5f / %.5f mm, "
                "%d joint positions within %.4f mm, skinned vertices within %.4f mm\n",
                ours.rest.size(), source.rest.size(), ours.materials.size(), 1e3 * ours_to_source, 1e3 * source_to_ours,
                joints.compared, 1e3 * joints.max_error_m, 1e3 * walk_skin);

    // The tube: its rest surface is the mesh given, and a turned bind joint deforms as bound.
    const json& tube_report = reports[2];
    const test::BlenderMatch tube_joints = test::compare_with_blender(tube_report, mixed, walk_frames, 1.0, true);
    const BlenderMesh tube_mesh = blender_mesh(tube_report);
    std::vector<Eigen::Vector3d> given;
    for (const auto& part : tube.parts)
        for (const auto& p : part.positions) given.push_back(p.cast<double>());
    EXPECT_EQ(tube_mesh.names.size(), 2u);
    // Blender's loops (its polygons and their corners in file order) carry the tube's UVs.
    const auto torso = std::find(tube_mesh.names.begin(), tube_mesh.names.end(), "torso") - tube_mesh.names.begin();
    ASSERT_LT(static_cast<std::size_t>(torso), tube_mesh.names.size());
    const auto& loops = tube_mesh.loop_uvs[torso];
    ASSERT_EQ(loops.size(), tube.parts[0].indices.size()) << "torso UV loops";
    double worst_uv = 0;
    for (std::size_t k = 0; k < loops.size(); ++k)
        worst_uv = std::max(worst_uv, (loops[k] - tube.parts[0].uvs[tube.parts[0].indices[k]].cast<double>()).norm());
    EXPECT_LT(worst_uv, 1e-6);
    EXPECT_EQ(tube_mesh.textures, (std::map<std::string, std::string>{{"Shirt", "shirt.png"}})) << "the texture by file name";
    EXPECT_TRUE(ours.textures.empty()) << "the Blender character has no texture";
    EXPECT_EQ(tube_mesh.rest.size(), given.size() - tube.parts[0].positions.size() / 2) << "welded control points";
    EXPECT_LT(farthest_from(tube_mesh.rest, given), 1e-5);
    EXPECT_LT(farthest_from(given, tube_mesh.rest), 1e-5);
    const double tube_skin = worst_deformation_error(tube_report, tube_mesh, mixed, skeleton_bind_world(mixed.skeleton, &tube));
    EXPECT_LT(tube_skin, 1e-3) << "metres between Blender's skinned tube and huecap's";
    std::printf("[ blender  ] tube.fbx: %zu vertices, %d joint positions within %.4f mm, skinned vertices within %.4f mm\n",
                tube_mesh.rest.size(), tube_joints.compared, 1e3 * tube_joints.max_error_m, 1e3 * tube_skin);
}

}  // namespace
}  // namespace huecap
