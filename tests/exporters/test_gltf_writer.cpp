// The glTF writer, checked by reading its files back with tinygltf (structure, keys, skin), by
// the Khronos glTF validator and by assimp, on clips built here and on the CMU walk.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

#include "clip_fixtures.hpp"
#include "gltf_inspect.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;
using test::accessor_values;
using test::find_node;
using test::make_chain_clip;
using test::make_mixed_clip;
using test::parse_gltf_bytes;
using test::parse_gltf_file;
using test::joined;
using test::run_validator;
using test::ValidatorReport;

int end_site_count(const Skeleton& s) {
    int n = 0;
    for (const Joint& j : s.joints) n += j.end_site ? 1 : 0;
    return n;
}

int translation_tracks(const Clip& clip) {
    int n = 0;
    for (int j = 0; j < clip.joint_count(); ++j) {
        bool moves = j == 0 || clip.skeleton.joints[j].has_position_channels();
        for (int f = 0; f < clip.frame_count() && !moves; ++f)
            moves = clip.translation(f, j) != clip.skeleton.joints[j].offset;
        n += moves ? 1 : 0;
    }
    return n;
}

GltfWriteOptions with_mesh(bool mesh, bool binary) {
    GltfWriteOptions o;
    o.mesh = mesh;
    o.binary = binary;
    return o;
}

const tinygltf::Accessor& accessor(const tinygltf::Model& m, int i) { return m.accessors.at(i); }

// --- structure --------------------------------------------------------------------------------

TEST(GltfWriter, NodesSkinAndSceneFollowTheSkeleton) {
    const Clip clip = make_mixed_clip();
    const auto model = parse_gltf_bytes(gltf_to_bytes(clip, with_mesh(true, true)), true);
    const int joints = clip.joint_count(), ends = end_site_count(clip.skeleton);

    EXPECT_EQ(model.asset.version, "2.0");
    EXPECT_EQ(model.asset.generator, "huecap");
    ASSERT_EQ(static_cast<int>(model.nodes.size()), joints + ends + 1);  // + the body's node
    const auto parent = test::node_parents(model);
    for (int j = 0; j < joints; ++j) {
        const Joint& joint = clip.skeleton.joints[j];
        EXPECT_EQ(model.nodes[j].name, joint.name);
        EXPECT_EQ(parent[j], joint.parent) << joint.name;
        const auto& t = model.nodes[j].translation;
        const Eigen::Vector3d rest = t.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(t[0], t[1], t[2]);
        EXPECT_LT((rest - joint.offset).norm(), 1e-12) << joint.name;
        EXPECT_TRUE(model.nodes[j].rotation.empty()) << "rest rotations are identity";
        if (joint.end_site) {
            const int e = find_node(model, joint.name + "_End");
            ASSERT_GE(e, 0) << joint.name;
            EXPECT_EQ(parent[e], j);
            const auto& et = model.nodes[e].translation;
            ASSERT_EQ(et.size(), 3u);
            EXPECT_NEAR((Eigen::Vector3d(et[0], et[1], et[2]) - *joint.end_site).norm(), 0, 1e-12);
        }
    }

    ASSERT_EQ(model.skins.size(), 1u);
    const auto& skin = model.skins[0];
    EXPECT_EQ(static_cast<int>(skin.joints.size()), joints + ends);
    EXPECT_EQ(skin.skeleton, 0);
    std::set<int> unique(skin.joints.begin(), skin.joints.end());
    EXPECT_EQ(unique.size(), skin.joints.size());

    // The skinned body sits at the scene root with no transform of its own (the validator warns
    // otherwise, and engines ignore such transforms).
    ASSERT_EQ(model.scenes.size(), 1u);
    EXPECT_EQ(model.defaultScene, 0);
    const int body = find_node(model, "body");
    ASSERT_GE(body, 0);
    EXPECT_EQ(parent[body], -1);
    EXPECT_EQ(model.nodes[body].skin, 0);
    EXPECT_TRUE(model.nodes[body].translation.empty() && model.nodes[body].rotation.empty() &&
                model.nodes[body].scale.empty() && model.nodes[body].matrix.empty());
    EXPECT_EQ(model.scenes[0].nodes, (std::vector<int>{0, body}));
}

TEST(GltfWriter, EndSitesCanBeLeftOutAndNamesStayUnique) {
    Clip clip = make_mixed_clip(4);
    // A joint already called like an End Site would be: the End Site must get another name.
    clip.skeleton.joints[10].name = "Head_End";
    GltfWriteOptions o = with_mesh(false, true);
    auto model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
    std::set<std::string> names;
    for (const auto& n : model.nodes) EXPECT_TRUE(names.insert(n.name).second) << "repeated node name " << n.name;
    EXPECT_EQ(static_cast<int>(model.nodes.size()), clip.joint_count() + end_site_count(clip.skeleton));

    o.end_sites = false;
    model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
    EXPECT_EQ(static_cast<int>(model.nodes.size()), clip.joint_count());
    EXPECT_EQ(static_cast<int>(model.skins.at(0).joints.size()), clip.joint_count());
}

// --- animation --------------------------------------------------------------------------------

TEST(GltfWriter, AnimationKeysAreTheClipsFramesInOneHemisphere) {
    const Clip clip = make_mixed_clip(48, 30.0);
    const auto model = parse_gltf_bytes(gltf_to_bytes(clip, with_mesh(false, true)), true);
    ASSERT_EQ(model.animations.size(), 1u);
    const auto& anim = model.animations[0];
    EXPECT_EQ(static_cast<int>(anim.channels.size()), clip.joint_count() + translation_tracks(clip));
    EXPECT_EQ(translation_tracks(clip), 2);  // root and the prop
    EXPECT_EQ(anim.extras.Get("frame_rate").GetNumberAsDouble(), 30.0);
    EXPECT_EQ(anim.extras.Get("first_frame").GetNumberAsInt(), 1);

    std::set<std::pair<int, std::string>> targets;
    for (const auto& ch : anim.channels) {
        EXPECT_TRUE(targets.insert({ch.target_node, ch.target_path}).second) << "duplicate target";
        const auto& sampler = anim.samplers.at(ch.sampler);
        EXPECT_EQ(sampler.interpolation, "LINEAR");
        const auto& in = accessor(model, sampler.input);
        ASSERT_EQ(in.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
        ASSERT_EQ(static_cast<int>(in.count), clip.frame_count());
        const auto times = accessor_values(model, sampler.input);
        for (int f = 0; f < clip.frame_count(); ++f)
            ASSERT_EQ(times[f], static_cast<double>(static_cast<float>(f / clip.rate))) << "key " << f;
        ASSERT_EQ(in.minValues.size(), 1u);
        ASSERT_EQ(in.maxValues.size(), 1u);
        EXPECT_EQ(in.minValues[0], 0.0);
        EXPECT_EQ(in.maxValues[0], times.back());

        const int j = ch.target_node;
        ASSERT_LT(j, clip.joint_count()) << "only joints are animated";
        const auto v = accessor_values(model, sampler.output);
        ASSERT_EQ(static_cast<int>(accessor(model, sampler.output).count), clip.frame_count());
        if (ch.target_path == "rotation") {
            for (int f = 0; f < clip.frame_count(); ++f) {
                const Eigen::Quaterniond q(v[4 * f + 3], v[4 * f], v[4 * f + 1], v[4 * f + 2]);
                EXPECT_NEAR(q.norm(), 1.0, 1e-6) << "frame " << f;
                // The same rotation as the clip's (q and -q are the same rotation) ...
                EXPECT_NEAR(std::abs(q.dot(clip.rotation(f, j))), 1.0, 1e-6) << "frame " << f;
                // ... and on the same side as the key before, though the clip flips sign every frame.
                if (f > 0) {
                    const Eigen::Quaterniond p(v[4 * f - 1], v[4 * f - 4], v[4 * f - 3], v[4 * f - 2]);
                    EXPECT_GE(q.dot(p), 0.0) << "hemisphere jump at frame " << f << " of " << model.nodes[j].name;
                }
            }
        } else {
            ASSERT_EQ(ch.target_path, "translation");
            for (int f = 0; f < clip.frame_count(); ++f)
                EXPECT_NEAR((Eigen::Vector3d(v[3 * f], v[3 * f + 1], v[3 * f + 2]) - clip.translation(f, j)).norm(), 0,
                            1e-6);
        }
    }
}

// The file evaluated as an engine would (node hierarchy, animated TRS at each key) puts every
// joint and End Site where huecap's forward kinematics does.
void expect_same_world_positions(const Clip& clip, const tinygltf::Model& model, double tolerance) {
    ASSERT_EQ(model.animations.size(), 1u);
    for (int f = 0; f < clip.frame_count(); ++f) {
        const auto world = test::node_world(model, &model.animations[0], f);
        std::vector<Eigen::Isometry3d> fk;
        world_transforms(clip, f, fk);
        for (int j = 0; j < clip.joint_count(); ++j) {
            const std::string& name = clip.skeleton.joints[j].name;
            const int node = find_node(model, name);
            ASSERT_GE(node, 0) << name;
            ASSERT_LT((world[node].translation() - fk[j].translation()).norm(), tolerance)
                << name << " at frame " << f;
            if (const auto& end = clip.skeleton.joints[j].end_site) {
                const int e = find_node(model, name + "_End");
                ASSERT_GE(e, 0);
                ASSERT_LT((world[e].translation() - fk[j] * *end).norm(), tolerance) << name << "_End at frame " << f;
            }
        }
    }
}

TEST(GltfWriter, EvaluatedFileMatchesForwardKinematics) {
    const Clip clip = make_mixed_clip();
    expect_same_world_positions(clip, parse_gltf_bytes(gltf_to_bytes(clip, with_mesh(true, false)), false),
                                1e-5 * clip.skeleton.rest_height());
}

// --- skin and body ----------------------------------------------------------------------------

void expect_ibms_invert_rest_pose(const tinygltf::Model& model) {
    ASSERT_EQ(model.skins.size(), 1u);
    const auto& skin = model.skins[0];
    const auto& ibm_accessor = accessor(model, skin.inverseBindMatrices);
    EXPECT_EQ(ibm_accessor.type, TINYGLTF_TYPE_MAT4);
    ASSERT_EQ(ibm_accessor.count, skin.joints.size());
    const auto ibm = accessor_values(model, skin.inverseBindMatrices);
    const auto rest = test::node_world(model, nullptr, 0);
    for (std::size_t i = 0; i < skin.joints.size(); ++i) {
        Eigen::Matrix4d m;
        for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = ibm[16 * i + k];  // column-major
        const Eigen::Matrix4d product = m * rest[skin.joints[i]].matrix();
        EXPECT_LT((product - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-5)
            << model.nodes[skin.joints[i]].name;
    }
}

TEST(GltfWriter, InverseBindMatricesUndoTheRestPose) {
    const Clip clip = make_mixed_clip(3);
    expect_ibms_invert_rest_pose(parse_gltf_bytes(gltf_to_bytes(clip, with_mesh(true, true)), true));
}

TEST(GltfWriter, BodyMeshIsSkinnedToTheJoints) {
    const Clip clip = make_mixed_clip(3);
    for (BodyMeshStyle style : {BodyMeshStyle::Capsule, BodyMeshStyle::Box}) {
        GltfWriteOptions o = with_mesh(true, true);
        o.mesh_style = style;
        const auto model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
        ASSERT_EQ(model.meshes.size(), 1u) << body_mesh_style_name(style);
        ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
        const auto& p = model.meshes[0].primitives[0];
        EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
        EXPECT_GE(p.material, 0);
        for (const char* a : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"}) ASSERT_TRUE(p.attributes.count(a)) << a;
        const int vertices = static_cast<int>(accessor(model, p.attributes.at("POSITION")).count);
        ASSERT_GT(vertices, 0);

        const auto& pos = accessor(model, p.attributes.at("POSITION"));
        const auto xyz = accessor_values(model, p.attributes.at("POSITION"));
        ASSERT_EQ(pos.minValues.size(), 3u);
        for (int c = 0; c < 3; ++c) {
            double lo = xyz[c], hi = xyz[c];
            for (int v = 0; v < vertices; ++v) lo = std::min(lo, xyz[3 * v + c]), hi = std::max(hi, xyz[3 * v + c]);
            EXPECT_EQ(pos.minValues[c], lo);
            EXPECT_EQ(pos.maxValues[c], hi);
        }
        const auto normals = accessor_values(model, p.attributes.at("NORMAL"));
        for (int v = 0; v < vertices; ++v)
            ASSERT_NEAR(Eigen::Vector3d(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]).norm(), 1, 1e-5);

        EXPECT_EQ(accessor(model, p.attributes.at("JOINTS_0")).componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
        const auto joints = accessor_values(model, p.attributes.at("JOINTS_0"));
        const auto weights = accessor_values(model, p.attributes.at("WEIGHTS_0"));
        std::set<int> used;
        for (int v = 0; v < vertices; ++v) {
            double sum = 0;
            for (int k = 0; k < 4; ++k) {
                sum += weights[4 * v + k];
                ASSERT_LT(joints[4 * v + k], model.skins[0].joints.size());
                if (weights[4 * v + k] > 0) used.insert(static_cast<int>(joints[4 * v + k]));
            }
            ASSERT_NEAR(sum, 1.0, 1e-6);
        }
        // Joints with a bone of some length move part of the body.
        EXPECT_TRUE(used.count(clip.skeleton.find("LeftUpLeg")));
        EXPECT_TRUE(used.count(clip.skeleton.find("Head")));

        const auto indices = accessor_values(model, p.indices);
        EXPECT_EQ(indices.size() % 3, 0u);
        for (double i : indices) ASSERT_LT(i, vertices);
    }
}

TEST(GltfWriter, MeshNoneLeavesTheSkeletonOnly) {
    const Clip clip = make_mixed_clip(3);
    for (GltfWriteOptions o : {with_mesh(false, true), [] {
             GltfWriteOptions n;
             n.mesh_style = BodyMeshStyle::None;
             return n;
         }()}) {
        const auto model = parse_gltf_bytes(gltf_to_bytes(clip, o), true);
        EXPECT_TRUE(model.meshes.empty());
        EXPECT_TRUE(model.materials.empty());
        EXPECT_EQ(find_node(model, "body"), -1);
        EXPECT_EQ(model.scenes.at(0).nodes, std::vector<int>{0});
        // The skin stays: importers (Blender's among them) make an armature of its joints.
        EXPECT_EQ(model.skins.size(), 1u);
    }
}

TEST(GltfWriter, LargeSkeletonsUseSixteenBitJoints) {
    const Clip clip = make_chain_clip(300, 2);
    const auto model = parse_gltf_bytes(gltf_to_bytes(clip, with_mesh(true, true)), true);
    const auto& p = model.meshes.at(0).primitives.at(0);
    EXPECT_EQ(accessor(model, p.attributes.at("JOINTS_0")).componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    const auto joints = accessor_values(model, p.attributes.at("JOINTS_0"));
    EXPECT_GT(*std::max_element(joints.begin(), joints.end()), 255.0);
}

// --- files, errors ----------------------------------------------------------------------------

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
    return out;
}

TEST(GltfWriter, ExtensionChoosesTheContainer) {
    const fs::path dir = test::scratch_dir("gltf_extension");
    const Clip clip = make_mixed_clip(5);
    write_gltf(clip, dir / "a.glb");
    write_gltf(clip, dir / "b.GLTF");
    EXPECT_EQ(read_file(dir / "a.glb").substr(0, 4), "glTF");
    const std::string text = read_file(dir / "b.GLTF");
    EXPECT_EQ(text.front(), '{');
    EXPECT_NE(text.find("data:application/octet-stream;base64,"), std::string::npos) << "buffer embedded";
    // The options' binary overrides the extension.
    write_gltf(clip, dir / "c.gltf", with_mesh(true, true));
    EXPECT_EQ(read_file(dir / "c.gltf").substr(0, 4), "glTF");
    EXPECT_EQ(files_in(dir).size(), 3u) << "no temporary files left";
}

TEST(GltfWriter, BadClipsAreRefusedWithoutLeavingAFile) {
    const fs::path dir = test::scratch_dir("gltf_errors");
    auto expect_refused = [&](const Clip& clip, const fs::path& name, const std::string& says) {
        try {
            write_gltf(clip, dir / name);
            ADD_FAILURE() << "no error for " << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(dir / name));
    };
    Clip nan = make_mixed_clip(5);
    nan.rotation(3, 2).coeffs()(1) = std::numeric_limits<double>::quiet_NaN();
    expect_refused(nan, "nan.glb", "LeftUpLeg");
    Clip no_rate = make_mixed_clip(5);
    no_rate.rate = 0;
    expect_refused(no_rate, "rate.glb", "frame rate");
    Clip short_clip = make_mixed_clip(5);
    short_clip.translations.pop_back();
    expect_refused(short_clip, "sizes.gltf", "translations");
    Clip loop = make_mixed_clip(5);
    loop.skeleton.joints[3].parent = 5;
    expect_refused(loop, "order.glb", "depth-first");
    expect_refused(make_mixed_clip(5), "take.fbx", ".gltf or .glb");
    EXPECT_TRUE(files_in(dir).empty()) << "no temporary files left";
}

// --- the Khronos validator and assimp ---------------------------------------------------------

struct Written {
    fs::path path;
    bool mesh;
};

// Each file: 0 errors, 0 warnings and no information messages except, without a body, that
// the skin is not used by a mesh (it is there on purpose, for importers to find the skeleton).
void expect_valid(const std::vector<Written>& files) {
    std::vector<fs::path> paths;
    for (const auto& w : files) paths.push_back(w.path);
    const auto reports = run_validator(paths);
    for (const auto& w : files) {
        const auto it = reports.find(w.path.filename().string());
        ASSERT_NE(it, reports.end()) << w.path;
        const ValidatorReport& r = it->second;
        EXPECT_EQ(r.errors, 0) << w.path << "\n" << joined(r.messages);
        EXPECT_EQ(r.warnings, 0) << w.path << "\n" << joined(r.messages);
        if (w.mesh) {
            EXPECT_EQ(r.infos, 0) << w.path << "\n" << joined(r.messages);
        } else {
            EXPECT_LE(r.infos, 1) << w.path << "\n" << joined(r.messages);
            for (const auto& m : r.messages) EXPECT_EQ(m.rfind("UNUSED_OBJECT at /skins/0", 0), 0u) << m;
        }
    }
}

struct AssimpCounts {
    int nodes_named_as_joints = 0;
    int bones = 0;  // in the first mesh
    int animations = 0;
    int channels = 0;
    int keys_min = 0, keys_max = 0;
    double duration_s = 0;
};

AssimpCounts load_with_assimp(const fs::path& path, const Clip& clip) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    AssimpCounts c;
    EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
    if (!scene) return c;
    std::set<std::string> joint_names;
    for (const Joint& j : clip.skeleton.joints) joint_names.insert(j.name);
    std::vector<const aiNode*> stack{scene->mRootNode};
    while (!stack.empty()) {
        const aiNode* n = stack.back();
        stack.pop_back();
        c.nodes_named_as_joints += joint_names.count(n->mName.C_Str()) ? 1 : 0;
        for (unsigned i = 0; i < n->mNumChildren; ++i) stack.push_back(n->mChildren[i]);
    }
    if (scene->mNumMeshes > 0) c.bones = static_cast<int>(scene->mMeshes[0]->mNumBones);
    c.animations = static_cast<int>(scene->mNumAnimations);
    if (c.animations > 0) {
        const aiAnimation* a = scene->mAnimations[0];
        c.channels = static_cast<int>(a->mNumChannels);
        c.keys_min = c.keys_max = a->mNumChannels ? static_cast<int>(a->mChannels[0]->mNumRotationKeys) : 0;
        for (unsigned i = 0; i < a->mNumChannels; ++i) {
            c.keys_min = std::min(c.keys_min, static_cast<int>(a->mChannels[i]->mNumRotationKeys));
            c.keys_max = std::max(c.keys_max, static_cast<int>(a->mChannels[i]->mNumRotationKeys));
        }
        c.duration_s = a->mTicksPerSecond > 0 ? a->mDuration / a->mTicksPerSecond : a->mDuration;
    }
    return c;
}

void expect_assimp_loads(const Written& w, const Clip& clip) {
    const AssimpCounts c = load_with_assimp(w.path, clip);
    EXPECT_EQ(c.nodes_named_as_joints, clip.joint_count()) << w.path;
    EXPECT_EQ(c.bones, w.mesh ? clip.joint_count() + end_site_count(clip.skeleton) : 0) << w.path;
    EXPECT_EQ(c.animations, 1) << w.path;
    EXPECT_EQ(c.channels, clip.joint_count()) << w.path;  // assimp merges T and R per node
    EXPECT_EQ(c.keys_min, clip.frame_count()) << w.path;
    EXPECT_EQ(c.keys_max, clip.frame_count()) << w.path;
    EXPECT_NEAR(c.duration_s, (clip.frame_count() - 1) / clip.rate, 1e-3) << w.path;
}

std::vector<Written> write_all_variants(const Clip& clip, const fs::path& dir, const std::string& stem) {
    std::vector<Written> out;
    for (bool mesh : {true, false})
        for (const char* ext : {".glb", ".gltf"}) {
            Written w{dir / (stem + (mesh ? "_body" : "_none") + ext), mesh};
            GltfWriteOptions o;
            o.mesh = mesh;
            write_gltf(clip, w.path, o);
            out.push_back(w);
        }
    return out;
}

TEST(GltfWriterExternal, ValidatorAndAssimpAcceptEveryVariant) {
    const fs::path dir = test::scratch_dir("gltf_validate");
    const Clip clip = make_mixed_clip();
    auto files = write_all_variants(clip, dir, "mixed");
    GltfWriteOptions box;
    box.mesh_style = BodyMeshStyle::Box;
    write_gltf(clip, dir / "mixed_box.glb", box);
    files.push_back({dir / "mixed_box.glb", true});
    // One frame (a still pose), and a skeleton with more than 256 joints.
    write_gltf(make_mixed_clip(1), dir / "still.glb");
    files.push_back({dir / "still.glb", true});
    write_gltf(make_chain_clip(300, 3), dir / "chain300.glb");
    files.push_back({dir / "chain300.glb", true});
    // No frames at all: the skeleton and body in the rest pose, no animation.
    Clip rest = make_mixed_clip(0);
    rest.rate = 0;
    write_gltf(rest, dir / "rest.gltf");
    files.push_back({dir / "rest.gltf", true});
    EXPECT_TRUE(parse_gltf_file(dir / "rest.gltf").animations.empty());
    expect_valid(files);
    for (int i = 0; i < 4; ++i) expect_assimp_loads(files[i], clip);
}

// The harness itself must be able to fail: a file the validator rejects makes the script exit
// 1 with the errors in its summary, and an unreadable file makes it exit 2.
TEST(GltfWriterExternal, ValidatorScriptReportsBrokenFiles) {
    const fs::path dir = test::scratch_dir("gltf_validate_broken");
    GltfWriteOptions o;
    o.binary = false;
    std::string text = gltf_to_bytes(make_mixed_clip(4), o);
    const std::string version = "\"version\":\"2.0\"";
    ASSERT_NE(text.find(version), std::string::npos);
    text.replace(text.find(version), version.size(), "\"version\":\"3.0\"");
    write_file_atomically(dir / "broken.gltf", text);
    const std::string script = "node " + test::shell_quote((test::scripts_dir() / "validate_gltf.mjs").string());
    const auto broken = test::run_command(script + " " + test::shell_quote((dir / "broken.gltf").string()));
    EXPECT_EQ(broken.exit_code, 1) << broken.output;
    const auto summary = nlohmann::json::parse(broken.output, nullptr, false);
    ASSERT_FALSE(summary.is_discarded()) << broken.output;
    EXPECT_GT(summary["numErrors"].get<int>(), 0) << broken.output;
    const auto missing = test::run_command(script + " " + test::shell_quote((dir / "missing.glb").string()));
    EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

TEST(GltfWriterExternal, CmuWalkIsValidAndMatchesForwardKinematics) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    BvhReadOptions read;
    read.scale = *metres_per_unit("cmu");
    const Clip clip = read_bvh(bvh, read);
    ASSERT_EQ(clip.joint_count(), 31);
    ASSERT_EQ(clip.frame_count(), 994);
    ASSERT_EQ(end_site_count(clip.skeleton), 7);

    const fs::path dir = test::scratch_dir("gltf_cmu");
    const auto files = write_all_variants(clip, dir, "cmu_131_01");
    expect_valid(files);
    for (const auto& w : files) expect_assimp_loads(w, clip);

    const auto model = parse_gltf_file(files[0].path);
    expect_ibms_invert_rest_pose(model);
    EXPECT_EQ(static_cast<int>(model.animations.at(0).channels.size()), 31 + 1);  // rotations + root translation
    expect_same_world_positions(clip, model, 1e-5 * clip.skeleton.rest_height());
    // The GLB and the .gltf hold the same model.
    const auto text_model = parse_gltf_file(files[1].path);
    EXPECT_EQ(text_model.buffers.at(0).data, model.buffers.at(0).data);
}

// glTF written by huecap, read by `huecap convert` (assimp) to BVH, with and without the body
// mesh: the same joints, parents and End Sites (a skin lists the End Sites too, and assimp gives
// each bone that weighs nothing one weight of zero: they must stay End Sites, not become
// joints; without a skin, a root joint with one child is the scene's only root node, and stays
// a joint), on generated rigs with End Sites on leaves and mid-chain, the CMU walk (7 End Sites)
// and the Bandai-Namco bow (5).
TEST(GltfWriterExternal, RoundTripThroughConvertKeepsEndSites) {
    std::vector<std::pair<std::string, Clip>> clips{{"mixed", make_mixed_clip(12)},
                                                    {"chain", make_chain_clip(20, 6)},
                                                    {"orders", test::make_rotation_order_clip(2, 8)}};
    const auto data = test::shared_data_dir();
    if (data && fs::exists(*data / "bvh/bandai_dataset-1_bow_normal_001.bvh")) {
        BvhReadOptions cm;
        cm.scale = 0.01;
        clips.push_back({"bandai_bow", read_bvh(*data / "bvh/bandai_dataset-1_bow_normal_001.bvh", cm)});
        BvhReadOptions cmu;
        cmu.scale = *metres_per_unit("cmu");
        clips.push_back({"cmu_131_01", test::first_frames(read_bvh(*data / "bvh/cmu_131_01.bvh", cmu), 30)});
    } else {
        std::printf("[ skipped  ] the Bandai-Namco and CMU takes: shared data not found (set HUECAP_DATA)\n");
    }
    const fs::path dir = test::scratch_dir("gltf_round_trip");
    for (const auto& [name, clip] : clips)
        for (bool mesh : {true, false})
            for (const char* ext : {".glb", ".gltf"}) {
                const std::string what = name + (mesh ? "_body" : "_none") + ext;
                const fs::path gltf = dir / what, bvh = dir / (what + ".bvh");
                write_gltf(clip, gltf, with_mesh(mesh, std::string(ext) == ".glb"));
                const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                                 test::shell_quote(gltf.string()) + " " + test::shell_quote(bvh.string()));
                ASSERT_EQ(r.exit_code, 0) << what << ": " << r.output;
                const Clip back = read_bvh(bvh);
                ASSERT_EQ(back.joint_count(), clip.joint_count()) << what;
                EXPECT_EQ(end_site_count(back.skeleton), end_site_count(clip.skeleton)) << what;
                for (int j = 0; j < clip.joint_count(); ++j) {
                    const Joint &a = clip.skeleton.joints[j], &b = back.skeleton.joints[j];
                    EXPECT_EQ(b.name, a.name) << what;
                    EXPECT_EQ(b.parent, a.parent) << what << ": " << a.name;
                    ASSERT_EQ(b.end_site.has_value(), a.end_site.has_value()) << what << ": " << a.name;
                    if (a.end_site) {
                        EXPECT_LT((*b.end_site - *a.end_site).norm(), 1e-6 * clip.skeleton.rest_height()) << what << ": " << a.name;
                    }
                }
            }
}

}  // namespace
}  // namespace huecap
