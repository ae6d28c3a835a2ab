// The glTF writer with a user's character mesh (what `--onto RIG` writes): a skinned mesh built
// here, and the Blender-made A-pose character through the real CLI, checked by the Khronos
// validator, by assimp and by reading the file back with tinygltf and skinning it by hand.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "character_checks.hpp"
#include "character_fixtures.hpp"
#include "clip_fixtures.hpp"
#include "gltf_inspect.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "import/blender_rigs.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;
using test::accessor_values;
using test::expected_weights;
using test::farthest_from;
using test::make_tube_character;
using test::parse_gltf_bytes;

struct FilePrimitive {
    std::string node;
    std::vector<Eigen::Vector3d> positions, normals;
    std::vector<std::map<std::string, double>> weights;  // joint name -> weight, zero weights left out
    std::vector<std::array<int, 4>> joints;              // skin joint slots
    std::vector<std::array<double, 4>> raw_weights;
    std::vector<double> colour;
    std::string material;
    std::size_t index_count = 0;
};

std::vector<Eigen::Vector3d> as_points(const std::vector<double>& v) {
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) out.emplace_back(v[i], v[i + 1], v[i + 2]);
    return out;
}

// Every skinned mesh node of the file, decoded.
std::vector<FilePrimitive> skinned_primitives(const tinygltf::Model& model) {
    std::vector<FilePrimitive> out;
    for (const auto& node : model.nodes) {
        if (node.mesh < 0) continue;
        EXPECT_EQ(node.skin, 0) << node.name;
        for (const auto& p : model.meshes.at(node.mesh).primitives) {
            FilePrimitive fp;
            fp.node = node.name;
            fp.positions = as_points(accessor_values(model, p.attributes.at("POSITION")));
            fp.normals = as_points(accessor_values(model, p.attributes.at("NORMAL")));
            const auto joints = accessor_values(model, p.attributes.at("JOINTS_0"));
            const auto weights = accessor_values(model, p.attributes.at("WEIGHTS_0"));
            const auto& skin = model.skins.at(0);
            for (std::size_t v = 0; v < fp.positions.size(); ++v) {
                std::map<std::string, double> w;
                std::array<int, 4> slots{};
                std::array<double, 4> raw{};
                for (int k = 0; k < 4; ++k) {
                    slots[k] = static_cast<int>(joints.at(4 * v + k));
                    raw[k] = weights.at(4 * v + k);
                    if (raw[k] != 0) w[model.nodes.at(skin.joints.at(slots[k])).name] += raw[k];
                }
                fp.weights.push_back(w);
                fp.joints.push_back(slots);
                fp.raw_weights.push_back(raw);
            }
            const auto& material = model.materials.at(p.material);
            fp.material = material.name;
            fp.colour = material.pbrMetallicRoughness.baseColorFactor;
            fp.index_count = model.accessors.at(p.indices).count;
            out.push_back(std::move(fp));
        }
    }
    return out;
}

// Linear blend skinning of one primitive with the file's joints (rest: nullptr animation).
std::vector<Eigen::Vector3d> skin_file_mesh(const tinygltf::Model& model, const FilePrimitive& p,
                                            const tinygltf::Animation* animation, int key) {
    const auto world = test::node_world(model, animation, key);
    const auto& skin = model.skins.at(0);
    const auto ibm = accessor_values(model, skin.inverseBindMatrices);
    std::vector<Eigen::Matrix4d> joint_matrix;
    for (std::size_t i = 0; i < skin.joints.size(); ++i) {
        Eigen::Matrix4d m;
        for (int c = 0; c < 16; ++c) m(c % 4, c / 4) = ibm.at(16 * i + c);
        joint_matrix.push_back(world.at(skin.joints[i]).matrix() * m);
    }
    std::vector<Eigen::Vector3d> out;
    for (std::size_t v = 0; v < p.positions.size(); ++v) {
        Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
        for (int k = 0; k < 4; ++k) m += p.raw_weights[v][k] * joint_matrix.at(p.joints[v][k]);
        out.push_back((m * p.positions[v].homogeneous()).head<3>());
    }
    return out;
}

const tinygltf::Animation* take(const tinygltf::Model& model) {
    return model.animations.empty() ? nullptr : &model.animations[0];
}

struct CharacterFile {
    Clip clip;
    CharacterMesh mesh;
    tinygltf::Model model;
    std::vector<FilePrimitive> primitives;
};

CharacterFile write_and_read(bool binary) {
    CharacterFile f;
    f.clip = test::make_mixed_clip(24);
    f.mesh = make_tube_character(f.clip.skeleton);
    GltfWriteOptions o;
    o.binary = binary;
    o.character = &f.mesh;
    f.model = parse_gltf_bytes(gltf_to_bytes(f.clip, o), binary);
    f.primitives = skinned_primitives(f.model);
    return f;
}

TEST(GltfCharacter, PartsReplaceTheBodyWithTheirMaterials) {
    const CharacterFile f = write_and_read(true);
    ASSERT_EQ(f.primitives.size(), f.mesh.parts.size());
    EXPECT_EQ(test::find_node(f.model, "body"), -1) << "the capsule body is left out";
    EXPECT_EQ(f.model.materials.size(), 2u);
    for (std::size_t i = 0; i < f.mesh.parts.size(); ++i) {
        const CharacterMeshPart& part = f.mesh.parts[i];
        const FilePrimitive& p = f.primitives[i];
        EXPECT_EQ(p.node, part.name);
        EXPECT_EQ(p.material, part.material);
        ASSERT_EQ(p.colour.size(), 4u);
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(p.colour[c], part.base_colour[c], 1e-6) << part.name;
        EXPECT_EQ(p.positions.size(), part.positions.size()) << part.name;
        EXPECT_EQ(p.index_count, part.indices.size()) << part.name;
    }
    // Every mesh node at the scene root (skinned meshes ignore their node's transform).
    const auto parent = test::node_parents(f.model);
    for (const auto& p : f.primitives) EXPECT_EQ(parent.at(test::find_node(f.model, p.node)), -1) << p.node;
}

TEST(GltfCharacter, PartsOfOneMeshShareANodeWithAPrimitivePerMaterial) {
    const Clip clip = test::make_mixed_clip(4);
    CharacterMesh mesh = make_tube_character(clip.skeleton);
    mesh.parts[1].name = mesh.parts[0].name;  // as assimp splits one mesh by material
    GltfWriteOptions o;
    o.character = &mesh;
    const auto model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
    const auto primitives = skinned_primitives(model);
    ASSERT_EQ(primitives.size(), 2u);
    EXPECT_EQ(primitives[0].node, mesh.parts[0].name);
    EXPECT_EQ(primitives[1].node, mesh.parts[0].name);
    EXPECT_EQ(model.meshes.size(), 1u);
    EXPECT_EQ(primitives[0].material, "Shirt");
    EXPECT_EQ(primitives[1].material, "Skin");
    EXPECT_EQ(primitives[1].positions.size(), mesh.parts[1].positions.size());
}

TEST(GltfCharacter, WeightsAreTheFourStrongestRenormalised) {
    const CharacterFile f = write_and_read(true);
    ASSERT_EQ(f.primitives.size(), f.mesh.parts.size());
    int five_influence_vertices = 0;
    for (std::size_t i = 0; i < f.mesh.parts.size(); ++i)
        for (std::size_t v = 0; v < f.mesh.parts[i].positions.size(); ++v) {
            const auto& raw = f.primitives[i].raw_weights[v];
            float sum = 0;  // in float32, as engines and the validator add them
            for (double w : raw) sum += static_cast<float>(w);
            EXPECT_NEAR(sum, 1.0f, 2e-7f) << f.mesh.parts[i].name << " vertex " << v;
            EXPECT_TRUE(test::same_weights(f.primitives[i].weights[v], expected_weights(f.mesh, f.mesh.parts[i].influences[v]), 1e-6))
                << f.mesh.parts[i].name << " vertex " << v;
            std::map<std::string, int> distinct;
            for (const auto& in : f.mesh.parts[i].influences[v]) distinct[f.mesh.joint_names[in.joint]]++;
            five_influence_vertices += distinct.size() > 4 ? 1 : 0;
        }
    EXPECT_GT(five_influence_vertices, 0) << "the fixture must make the writer drop influences";
}

TEST(GltfCharacter, SkinnedRestPoseIsTheInputMesh) {
    for (bool binary : {true, false}) {
        const CharacterFile f = write_and_read(binary);
        ASSERT_EQ(f.primitives.size(), f.mesh.parts.size());
        double worst = 0;
        for (std::size_t i = 0; i < f.primitives.size(); ++i) {
            const auto skinned = skin_file_mesh(f.model, f.primitives[i], nullptr, 0);
            for (std::size_t v = 0; v < skinned.size(); ++v)
                worst = std::max(worst, (skinned[v] - f.mesh.parts[i].positions[v].cast<double>()).norm());
        }
        EXPECT_LT(worst, 1e-6) << (binary ? "glb" : "gltf") << ": metres between skinned rest and input";
    }
}

// At each key the file's skinning moves a vertex as the clip's joints, blended by the weights:
// computed here from forward kinematics (clip.hpp), not from the file.
TEST(GltfCharacter, AnimationDeformsTheMeshAsTheClipsJoints) {
    const CharacterFile f = write_and_read(true);
    const auto rest = f.clip.skeleton.rest_positions();
    std::vector<Eigen::Isometry3d> world;
    double worst = 0;
    for (int key : {0, 7, 23}) {
        world_transforms(f.clip, key, world);
        for (std::size_t i = 0; i < f.primitives.size(); ++i) {
            const auto skinned = skin_file_mesh(f.model, f.primitives[i], take(f.model), key);
            for (std::size_t v = 0; v < skinned.size(); ++v) {
                Eigen::Vector3d expected = Eigen::Vector3d::Zero();
                const Eigen::Vector3d p = f.mesh.parts[i].positions[v].cast<double>();
                for (const auto& [name, w] : expected_weights(f.mesh, f.mesh.parts[i].influences[v])) {
                    const int j = f.clip.skeleton.find(name);
                    expected += w * (world[j] * (p - rest[j]));
                }
                worst = std::max(worst, (skinned[v] - expected).norm());
            }
        }
    }
    EXPECT_LT(worst, 1e-5) << "metres between the file's skinning and forward kinematics";
}

TEST(GltfCharacter, NormalsAreUnitAndMissingOnesComeFromTheFaces) {
    const CharacterFile f = write_and_read(true);
    ASSERT_EQ(f.primitives.size(), 2u);
    for (const auto& p : f.primitives)
        for (const auto& n : p.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-6) << p.node;
    // The second part had none: each face normal points away from its tube's axis (the fixture
    // winds triangles outwards), so the vertex normal has a positive radial component.
    const CharacterMeshPart& limbs = f.mesh.parts[1];
    const auto& file = f.primitives[1];
    int outward = 0;
    for (std::size_t v = 0; v < limbs.positions.size(); ++v) {
        const std::size_t ring_start = v - v % 6;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int s = 0; s < 6; ++s) centre += limbs.positions[ring_start + s].cast<double>() / 6.0;
        outward += file.normals[v].dot(limbs.positions[v].cast<double>() - centre) > 0 ? 1 : 0;
    }
    EXPECT_EQ(outward, static_cast<int>(limbs.positions.size()));
}

TEST(GltfCharacter, InverseBindMatricesComeFromTheCharactersBindPose) {
    Clip clip = test::make_mixed_clip(4);
    CharacterMesh mesh = make_tube_character(clip.skeleton);
    // A bind pose with a turned joint: its matrix must be that pose's inverse, not the rest's.
    const int spine = clip.skeleton.find("Spine");
    const int k = static_cast<int>(std::find(mesh.joint_names.begin(), mesh.joint_names.end(), "Spine") -
                                   mesh.joint_names.begin());
    mesh.bind_world[k].linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    GltfWriteOptions o;
    o.character = &mesh;
    const auto model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
    const auto ibm = accessor_values(model, model.skins.at(0).inverseBindMatrices);
    Eigen::Matrix4d m;
    for (int c = 0; c < 16; ++c) m(c % 4, c / 4) = ibm.at(16 * spine + c);
    EXPECT_LT((m * mesh.bind_world[k].matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(GltfCharacter, BadMeshesAreRefusedWithoutLeavingAFile) {
    const Clip clip = test::make_mixed_clip(4);
    const fs::path dir = test::scratch_dir("gltf_character_bad");
    test::expect_broken_characters_refused(make_tube_character(clip.skeleton), dir, [&](const CharacterMesh& mesh) {
        GltfWriteOptions o;
        o.character = &mesh;
        write_gltf(clip, dir / "bad.glb", o);
    });
}

// --- the Khronos validator and assimp ----------------------------------------------------------

void expect_valid(const std::vector<fs::path>& files) {
    const auto reports = test::run_validator(files);
    for (const auto& f : files) {
        const auto it = reports.find(f.filename().string());
        ASSERT_NE(it, reports.end()) << f;
        EXPECT_EQ(it->second.errors, 0) << f << "\n" << test::joined(it->second.messages);
        EXPECT_EQ(it->second.warnings, 0) << f << "\n" << test::joined(it->second.messages);
        EXPECT_EQ(it->second.infos, 0) << f << "\n" << test::joined(it->second.messages);
    }
}

TEST(GltfCharacterExternal, ValidatorAndAssimpAcceptTheCharacter) {
    const fs::path dir = test::scratch_dir("gltf_character_valid");
    const Clip clip = test::make_mixed_clip(24);
    const CharacterMesh mesh = make_tube_character(clip.skeleton);
    GltfWriteOptions o;
    o.character = &mesh;
    std::vector<fs::path> files{dir / "character.glb", dir / "character.gltf"};
    for (const auto& f : files) write_gltf(clip, f, o);
    CharacterMesh one_mesh = mesh;
    one_mesh.parts[1].name = one_mesh.parts[0].name;
    GltfWriteOptions one;
    one.character = &one_mesh;
    write_gltf(clip, dir / "one_mesh.glb", one);
    expect_valid({files[0], files[1], dir / "one_mesh.glb"});
    for (const auto& f : files) {
        const test::AssimpCharacter a = test::read_character_with_assimp(f);
        EXPECT_EQ(a.meshes, 2) << f;
        EXPECT_EQ(a.vertices, mesh.vertex_count()) << f;
        EXPECT_EQ(a.unweighted_vertices, 0) << f;
        EXPECT_LT(a.worst_weight_sum_error, 1e-6) << f;
        EXPECT_EQ(a.materials, (std::set<std::string>{"Shirt", "Skin"})) << f;
        std::set<std::string> joints;
        for (const Joint& j : clip.skeleton.joints) joints.insert(j.name);
        for (const auto& b : a.bone_names) EXPECT_TRUE(joints.count(b)) << b;
        EXPECT_GE(a.bone_names.size(), 8u) << f;  // every joint with a bone below it
    }
}

// --- through the CLI: the CMU walk onto the Blender-made A-pose character ----------------------

// All vertices of Blender's own glTF export of the character, skinned at its rest.
std::vector<Eigen::Vector3d> blender_rest_vertices(const fs::path& glb) {
    const auto model = test::parse_gltf_file(glb);
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : skinned_primitives(model)) {
        const auto v = skin_file_mesh(model, p, nullptr, 0);
        out.insert(out.end(), v.begin(), v.end());
    }
    return out;
}

TEST(GltfCharacterExternal, CmuWalkOntoTheBlenderCharacterCarriesItsMesh) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    std::string why;
    const auto rigs = test::make_blender_rigs("character", why);
    if (!rigs) GTEST_SKIP() << why;
    const fs::path dir = test::scratch_dir("gltf_character_cli");
    const auto truth = blender_rest_vertices(*rigs / "character.glb");
    ASSERT_FALSE(truth.empty());

    for (const char* rig : {"character.fbx", "character.glb"}) {
        const fs::path out = dir / (fs::path(rig).stem().string() + "_" + fs::path(rig).extension().string().substr(1) + ".glb");
        const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                         test::shell_quote(bvh.string()) + " " + test::shell_quote(out.string()) +
                                         " --input-units cmu --onto " + test::shell_quote((*rigs / rig).string()));
        ASSERT_EQ(r.exit_code, 0) << r.output;
        expect_valid({out});

        const test::AssimpCharacter a = test::read_character_with_assimp(out);
        EXPECT_EQ(a.materials, (std::set<std::string>{"Skin", "Shirt", "Trousers"})) << rig;
        EXPECT_EQ(a.unweighted_vertices, 0) << rig;
        EXPECT_LT(a.worst_weight_sum_error, 1e-6) << rig;
        EXPECT_GE(a.bone_names.size(), 20u) << rig;  // the character's 22 bones, less ends without weights
        for (const auto& b : a.bone_names) EXPECT_EQ(b.rfind("mixamorig:", 0), 0u) << b;

        const auto model = test::parse_gltf_file(out);
        EXPECT_EQ(test::find_node(model, "body"), -1) << rig << ": the capsule body is left out";
        std::vector<Eigen::Vector3d> rest;
        int vertices = 0;
        for (const auto& p : skinned_primitives(model)) {
            vertices += static_cast<int>(p.positions.size());
            for (const auto& w : p.weights) {
                double sum = 0;
                for (const auto& [name, weight] : w) sum += weight;
                EXPECT_NEAR(sum, 1.0, 1e-6);
            }
            const auto v = skin_file_mesh(model, p, nullptr, 0);
            rest.insert(rest.end(), v.begin(), v.end());
        }
        EXPECT_EQ(vertices, a.vertices) << rig;
        // Same surface as Blender's own export at rest (vertex splitting differs between FBX and
        // glTF, so compared as point sets both ways).
        const double ours_to_blender = farthest_from(rest, truth), blender_to_ours = farthest_from(truth, rest);
        EXPECT_LT(ours_to_blender, 1e-4) << rig << ": metres to Blender's nearest rest vertex";
        EXPECT_LT(blender_to_ours, 1e-4) << rig << ": metres from Blender's vertices to ours";
        std::printf("%s: %d vertices, %zu weighted bones, rest surface within %.3g / %.3g mm of Blender's\n", rig,
                    vertices, a.bone_names.size(), 1e3 * ours_to_blender, 1e3 * blender_to_ours);
    }
}

// `huecap solve --onto`: the solver's skeleton retargeted onto the character, written with its mesh.
TEST(GltfCharacterExternal, SolveOntoTheBlenderCharacterCarriesItsMesh) {
    HUECAP_REQUIRE_DATA(c3d, "c3d/cmu_85_02.c3d");
    std::string why;
    const auto rigs = test::make_blender_rigs("character", why);
    if (!rigs) GTEST_SKIP() << why;
    const fs::path dir = test::scratch_dir("gltf_character_solve");
    const fs::path out = dir / "solved.glb", bvh = dir / "solved.bvh";
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " solve " +
                                     test::shell_quote(c3d.string()) + " --markerset cmu41 -o " +
                                     test::shell_quote(out.string()) + " -o " + test::shell_quote(bvh.string()) +
                                     " --quiet --onto " + test::shell_quote((*rigs / "character.fbx").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_valid({out});
    const test::AssimpCharacter a = test::read_character_with_assimp(out);
    EXPECT_EQ(a.materials, (std::set<std::string>{"Skin", "Shirt", "Trousers"}));
    EXPECT_EQ(a.unweighted_vertices, 0);
    EXPECT_LT(a.worst_weight_sum_error, 1e-6);
    const auto model = test::parse_gltf_file(out);
    EXPECT_EQ(test::find_node(model, "body"), -1);
    int vertices = 0;
    for (const auto& p : skinned_primitives(model)) vertices += static_cast<int>(p.positions.size());
    EXPECT_EQ(vertices, a.vertices);
    EXPECT_GT(vertices, 0);
    ASSERT_FALSE(model.animations.empty());
    EXPECT_GT(model.accessors.at(model.animations[0].samplers.at(0).input).count, 100u) << "the take's frames";
}

}  // namespace
}  // namespace huecap
