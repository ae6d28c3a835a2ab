// The binary FBX writer: every record read back by Blender's own FBX parser (fbx2json.py, which
// checks each end offset and null record), the scene read by assimp (names, parents, one
// animation of the right length), and a round trip FBX -> `huecap convert` -> BVH within 1 mm.
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "clip_fixtures.hpp"
#include "fbx_inspect.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;
constexpr double kTicks = 46186158000.0;

int end_site_count(const Clip& clip) {
    int n = 0;
    for (const Joint& j : clip.skeleton.joints) n += j.end_site ? 1 : 0;
    return n;
}

TEST(FbxWriter, TimeModeOfEveryRate) {
    EXPECT_EQ(fbx_time_mode(120), 1);
    EXPECT_EQ(fbx_time_mode(100), 2);
    EXPECT_EQ(fbx_time_mode(60), 3);
    EXPECT_EQ(fbx_time_mode(50), 4);
    EXPECT_EQ(fbx_time_mode(30), 6);
    EXPECT_EQ(fbx_time_mode(1.0 / 0.0333333), 6);  // a BVH's six-digit frame time
    EXPECT_EQ(fbx_time_mode(30 / 1.001), 9);
    EXPECT_EQ(fbx_time_mode(25), 10);
    EXPECT_EQ(fbx_time_mode(24), 11);
    EXPECT_EQ(fbx_time_mode(37.5), 14);
    EXPECT_EQ(fbx_time_mode(29.0), 14);
    EXPECT_EQ(fbx_frame_rate(1.0 / 0.0333333), 30.0);
    EXPECT_EQ(fbx_frame_rate(37.5), 37.5);
}

TEST(FbxWriter, RotationOrderEnumOfEveryAxisSequence) {
    // huecap lists the axes as the product (BVH's CHANNELS order), FBX as they apply: reversed.
    EXPECT_EQ(fbx_rotation_order({Axis::Z, Axis::Y, Axis::X}), 0);  // eEulerXYZ (CMU)
    EXPECT_EQ(fbx_rotation_order({Axis::Y, Axis::Z, Axis::X}), 1);  // eEulerXZY
    EXPECT_EQ(fbx_rotation_order({Axis::X, Axis::Z, Axis::Y}), 2);  // eEulerYZX
    EXPECT_EQ(fbx_rotation_order({Axis::Z, Axis::X, Axis::Y}), 3);  // eEulerYXZ (Bandai-Namco, huecap's default)
    EXPECT_EQ(fbx_rotation_order({Axis::Y, Axis::X, Axis::Z}), 4);  // eEulerZXY
    EXPECT_EQ(fbx_rotation_order({Axis::X, Axis::Y, Axis::Z}), 5);  // eEulerZYX
    EXPECT_THROW(fbx_rotation_order({Axis::X, Axis::X, Axis::Z}), Error);
}

// The family of rigs of every rotation order, written as BVH and read back by huecap's BVH
// reader: the rigs as a BVH file gives them to the FBX writer.
std::vector<Clip> rotation_order_rigs_through_bvh(const fs::path& dir) {
    std::vector<Clip> out;
    for (int v = 0; v < 6; ++v) {
        const fs::path bvh = dir / ("orders_" + std::to_string(v) + ".bvh");
        write_bvh(test::make_rotation_order_clip(v), bvh);
        out.push_back(read_bvh(bvh));
    }
    return out;
}

// huecap's order for an FBX RotationOrder enum value: the inverse of fbx_rotation_order.
RotationOrder order_of_fbx_enum(int value) {
    for (const RotationOrder& o : test::all_rotation_orders())
        if (fbx_rotation_order(o) == value) return o;
    ADD_FAILURE() << "RotationOrder " << value << " is not an Euler order";
    return kOrderZXY;
}

// Each joint's RotationOrder property and its X, Y, Z curves, found through the connections
// as an importer finds them, compose back into the clip's rotation at every frame; read as
// eEulerXYZ (the order ignored) they do not.
TEST(FbxWriter, CurvesComposeInEachJointsOwnRotationOrder) {
    if (!test::have_fbx2json()) GTEST_SKIP() << "Blender's io_scene_fbx (Debian package 'blender') is absent: FBX record checks skipped";
    const fs::path dir = test::scratch_dir("fbx_rotation_orders");
    std::set<int> enums_seen;
    int wrong_if_xyz = 0, compared = 0;
    double worst = 0;
    int variant = 0;
    for (const Clip& clip : rotation_order_rigs_through_bvh(dir)) {
        const fs::path file = dir / ("orders_" + std::to_string(variant++) + ".fbx");
        write_fbx(clip, file);
        const nlohmann::json top = test::fbx_records(file);
        const nlohmann::json objects = test::fbx_first(top, "Objects")[3];
        std::map<std::int64_t, std::string> model_name;
        std::map<std::int64_t, int> model_order;
        for (const auto& m : test::fbx_find(objects, "Model")) {
            const std::string full = m[1][1];
            model_name[m[1][0]] = full.substr(0, std::min(full.find('\0'), full.find("::")));  // name\0\1class
            const nlohmann::json props = test::fbx_first(m[3], "Properties70");
            for (const auto& p : props[3])
                if (p[1][0] == "RotationOrder") model_order[m[1][0]] = p[1][4];
        }
        std::map<std::int64_t, std::vector<float>> curve_keys;
        for (const auto& c : test::fbx_find(objects, "AnimationCurve"))
            curve_keys[c[1][0]] = test::fbx_first(c[3], "KeyValueFloat")[1][0].get<std::vector<float>>();
        std::map<std::int64_t, std::int64_t> rotation_node_model;  // curve node -> model
        std::map<std::int64_t, std::map<char, std::int64_t>> node_curves;
        const nlohmann::json connections = test::fbx_first(top, "Connections");
        for (const auto& c : test::fbx_find(connections[3], "C")) {
            if (c[1][0] != "OP") continue;
            const std::string prop = c[1][3];
            if (prop == "Lcl Rotation") rotation_node_model[c[1][1]] = c[1][2];
            if (prop.rfind("d|", 0) == 0) node_curves[c[1][2]][prop[2]] = c[1][1];
        }
        ASSERT_EQ(rotation_node_model.size(), static_cast<std::size_t>(clip.joint_count()));
        for (const auto& [node, model] : rotation_node_model) {
            const int j = clip.skeleton.find(model_name.at(model));
            ASSERT_GE(j, 0) << model_name.at(model);
            ASSERT_TRUE(model_order.count(model)) << "no RotationOrder on " << model_name.at(model);
            enums_seen.insert(model_order.at(model));
            const RotationOrder order = order_of_fbx_enum(model_order.at(model));
            EXPECT_EQ(order, clip.skeleton.joints[j].rotation_order()) << model_name.at(model);
            const auto& axes = node_curves.at(node);
            for (int f = 0; f < clip.frame_count(); ++f) {
                Eigen::Vector3d xyz;
                for (int k = 0; k < 3; ++k) xyz[k] = curve_keys.at(axes.at("XYZ"[k]))[f];
                const Eigen::Vector3d in_order(xyz[static_cast<int>(order[0])], xyz[static_cast<int>(order[1])],
                                               xyz[static_cast<int>(order[2])]);
                const Eigen::Quaterniond want = clip.rotation(f, j);
                const double e = euler_to_quaternion(order, in_order).angularDistance(want);
                worst = std::max(worst, e);
                ++compared;
                const Eigen::Quaterniond as_xyz = euler_to_quaternion({Axis::Z, Axis::Y, Axis::X},
                                                                      Eigen::Vector3d(xyz[2], xyz[1], xyz[0]));
                wrong_if_xyz += as_xyz.angularDistance(want) > 0.1 ? 1 : 0;
            }
        }
    }
    EXPECT_EQ(enums_seen, (std::set<int>{0, 1, 2, 3, 4, 5})) << "every FBX Euler order written";
    EXPECT_LT(worst, 1e-5) << "radians between the curves' rotation and the clip's";
    // Only the joints whose order is eEulerXYZ (one in six) must agree when the order is ignored.
    EXPECT_GT(wrong_if_xyz, compared * 2 / 3) << "the fixture must make ignoring the order visible";
}

// Blender's parser reads every record; global settings, objects, curves and keys are as written.
TEST(FbxWriter, BlenderParserReadsEveryRecordAtEveryRate) {
    if (!test::have_fbx2json()) GTEST_SKIP() << "Blender's io_scene_fbx (Debian package 'blender') is absent: FBX record checks skipped";
    const fs::path dir = test::scratch_dir("fbx_records");
    for (double rate : {24.0, 25.0, 30.0, 60.0, 120.0, 37.5}) {
        const int frames = 20;
        const Clip clip = test::make_mixed_clip(frames, rate);
        const fs::path file = dir / ("mixed_" + std::to_string(static_cast<int>(rate * 10)) + ".fbx");
        write_fbx(clip, file);
        EXPECT_EQ(read_file(file).substr(0, 23), std::string("Kaydara FBX Binary  \0\x1a\0", 23));
        const nlohmann::json top = test::fbx_records(file);
        ASSERT_FALSE(top.empty()) << file;
        const auto settings = test::fbx_first(top, "GlobalSettings");
        EXPECT_EQ(test::fbx_property(settings, "TimeMode"), fbx_time_mode(rate)) << rate;
        EXPECT_EQ(test::fbx_property(settings, "CustomFrameRate"), rate);
        EXPECT_EQ(test::fbx_property(settings, "UnitScaleFactor"), 1.0);
        EXPECT_EQ(test::fbx_property(settings, "UpAxis"), 1);
        EXPECT_EQ(test::fbx_property(settings, "FrontAxis"), 2);
        const nlohmann::json objects = test::fbx_first(top, "Objects")[3];
        const auto models = test::fbx_find(objects, "Model");
        EXPECT_EQ(models.size(), static_cast<std::size_t>(clip.joint_count() + end_site_count(clip)));
        for (const auto& m : models) EXPECT_EQ(m[1][2], "LimbNode");
        EXPECT_EQ(test::fbx_find(objects, "AnimationStack").size(), 1u);
        EXPECT_EQ(test::fbx_find(objects, "AnimationLayer").size(), 1u);
        // A rotation node per joint, translation nodes for the root and the prop.
        EXPECT_EQ(test::fbx_find(objects, "AnimationCurveNode").size(), static_cast<std::size_t>(clip.joint_count() + 2));
        const auto curves = test::fbx_find(objects, "AnimationCurve");
        EXPECT_EQ(curves.size(), static_cast<std::size_t>(3 * (clip.joint_count() + 2)));
        for (const auto& c : curves) {
            const nlohmann::json times = test::fbx_first(c[3], "KeyTime")[1][0];
            ASSERT_EQ(times.size(), static_cast<std::size_t>(frames));
            EXPECT_EQ(times[0], 0);
            EXPECT_EQ(times[frames - 1].get<std::int64_t>(), std::llround((frames - 1) / rate * kTicks));
            EXPECT_EQ(test::fbx_first(c[3], "KeyValueFloat")[1][0].size(), static_cast<std::size_t>(frames));
        }
        const nlohmann::json takes = test::fbx_first(top, "Takes");
        EXPECT_EQ(test::fbx_first(takes[3], "Take")[1][0], "Take");
    }
    // No frames: the skeleton alone, no animation stack.
    Clip rest = test::make_mixed_clip(0);
    rest.rate = 0;
    write_fbx(rest, dir / "rest.fbx");
    const nlohmann::json top = test::fbx_records(dir / "rest.fbx");
    const nlohmann::json objects = test::fbx_first(top, "Objects")[3];
    EXPECT_EQ(test::fbx_find(objects, "Model").size(), static_cast<std::size_t>(rest.joint_count() + end_site_count(rest)));
    EXPECT_TRUE(test::fbx_find(objects, "AnimationStack").empty());
}

TEST(FbxWriter, RefusesBadClipsWithoutAFileAndWritesTheSameBytesTwice) {
    const fs::path dir = test::scratch_dir("fbx_refused");
    Clip nan = test::make_mixed_clip(5);
    nan.rotation(3, 2).coeffs()(1) = NAN;
    Clip no_rate = test::make_mixed_clip(5);
    no_rate.rate = 0;
    Clip short_clip = test::make_mixed_clip(5);
    short_clip.translations.pop_back();
    for (const Clip* c : {&nan, &no_rate, &short_clip}) EXPECT_THROW(write_fbx(*c, dir / "bad.fbx"), Error);
    EXPECT_TRUE(fs::is_empty(dir));
    write_file_atomically(dir / "keep.fbx", "old");
    EXPECT_THROW(write_fbx(nan, dir / "keep.fbx"), Error);
    EXPECT_EQ(read_file(dir / "keep.fbx"), "old");
    const Clip clip = test::make_mixed_clip(30);
    EXPECT_EQ(fbx_to_bytes(clip), fbx_to_bytes(clip));
}

// Clips the external checks run on: built-in ones, and the real CMU and Bandai-Namco takes cut
// to a few seconds when the shared data is there.
struct NamedClip {
    std::string name;
    Clip clip;
};

std::vector<NamedClip> test_clips() {
    std::vector<NamedClip> out{{"mixed30", test::make_mixed_clip(48, 30.0)},
                               {"mixed37_5", test::make_mixed_clip(40, 37.5)},
                               {"chain24", test::make_chain_clip(40, 12, 24.0)}};
    // Rigs of every rotation order, as their BVH file gives them.
    const fs::path bvh_dir = test::scratch_dir("fbx_test_clips");
    int variant = 0;
    for (Clip& c : rotation_order_rigs_through_bvh(bvh_dir))
        out.push_back({"orders_" + std::to_string(variant++), std::move(c)});
    const auto data = test::shared_data_dir();
    if (data && fs::exists(*data / "bvh/cmu_131_01.bvh")) {
        BvhReadOptions cmu;
        cmu.scale = *metres_per_unit("cmu");
        out.push_back({"cmu_131_01", test::first_frames(read_bvh(*data / "bvh/cmu_131_01.bvh", cmu), 360)});
        BvhReadOptions cm;
        cm.scale = 0.01;
        out.push_back({"bandai_walk", read_bvh(*data / "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh", cm)});
    } else {
        std::printf("[ fbx      ] shared data not found: CMU and Bandai-Namco takes skipped\n");
    }
    return out;
}

const aiNode* find_node(const aiNode* n, const std::string& name) {
    if (name == n->mName.C_Str()) return n;
    for (unsigned i = 0; i < n->mNumChildren; ++i)
        if (const aiNode* f = find_node(n->mChildren[i], name)) return f;
    return nullptr;
}

TEST(FbxWriterExternal, AssimpReadsNamesParentsAndOneAnimation) {
    const fs::path dir = test::scratch_dir("fbx_assimp");
    for (const NamedClip& c : test_clips()) {
        const fs::path file = dir / (c.name + ".fbx");
        write_fbx(c.clip, file);
        Assimp::Importer importer;
        const aiScene* scene = importer.ReadFile(file.string(), 0);
        ASSERT_NE(scene, nullptr) << c.name << ": " << importer.GetErrorString();
        const Skeleton& skel = c.clip.skeleton;
        for (const Joint& j : skel.joints) {
            const aiNode* n = find_node(scene->mRootNode, j.name);
            ASSERT_NE(n, nullptr) << c.name << ": no node " << j.name;
            if (j.parent != kNoParent) {
                const aiNode* p = n->mParent;
                while (p && std::string(p->mName.C_Str()).find("$AssimpFbx$") != std::string::npos) p = p->mParent;
                ASSERT_NE(p, nullptr);
                EXPECT_EQ(p->mName.C_Str(), skel.joints[j.parent].name) << c.name << ": parent of " << j.name;
            }
            if (j.end_site) {
                EXPECT_NE(find_node(n, j.name + "_End"), nullptr) << c.name << ": " << j.name << "_End";
            }
        }
        ASSERT_EQ(scene->mNumAnimations, 1u) << c.name;
        const aiAnimation& a = *scene->mAnimations[0];
        ASSERT_GT(a.mTicksPerSecond, 0) << c.name;
        const double rate = fbx_frame_rate(c.clip.rate);
        EXPECT_NEAR(a.mDuration / a.mTicksPerSecond, (c.clip.frame_count() - 1) / rate, 1e-6) << c.name;
        EXPECT_EQ(a.mNumChannels, static_cast<unsigned>(skel.joint_count())) << c.name;
        for (unsigned k = 0; k < a.mNumChannels; ++k)
            EXPECT_EQ(a.mChannels[k]->mNumRotationKeys, static_cast<unsigned>(c.clip.frame_count()))
                << c.name << ": " << a.mChannels[k]->mNodeName.C_Str();
    }
}

// FBX written by huecap, read by `huecap convert` (assimp) to BVH: same joints, parents, End
// Sites, frames and rate, every joint at every frame within 1 mm.
TEST(FbxWriterExternal, RoundTripThroughConvertToBvhWithinAMillimetre) {
    const fs::path dir = test::scratch_dir("fbx_round_trip");
    for (const NamedClip& c : test_clips()) {
        const fs::path fbx = dir / (c.name + ".fbx"), bvh = dir / (c.name + "_back.bvh");
        write_fbx(c.clip, fbx);
        const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                         test::shell_quote(fbx.string()) + " " + test::shell_quote(bvh.string()));
        ASSERT_EQ(r.exit_code, 0) << r.output;
        const Clip back = read_bvh(bvh);
        ASSERT_EQ(back.joint_count(), c.clip.joint_count()) << c.name;
        ASSERT_EQ(back.frame_count(), c.clip.frame_count()) << c.name;
        EXPECT_NEAR(back.rate, fbx_frame_rate(c.clip.rate), 1e-3 * c.clip.rate) << c.name;
        for (int j = 0; j < back.joint_count(); ++j) {
            EXPECT_EQ(back.skeleton.joints[j].name, c.clip.skeleton.joints[j].name) << c.name;
            EXPECT_EQ(back.skeleton.joints[j].parent, c.clip.skeleton.joints[j].parent) << c.name;
            EXPECT_EQ(back.skeleton.joints[j].end_site.has_value(), c.clip.skeleton.joints[j].end_site.has_value())
                << c.name << ": " << c.clip.skeleton.joints[j].name;
        }
        double worst = 0;
        for (int f = 0; f < back.frame_count(); ++f) {
            const auto a = world_positions(c.clip, f), b = world_positions(back, f);
            for (int j = 0; j < back.joint_count(); ++j) worst = std::max(worst, (a[j] - b[j]).norm());
        }
        std::printf("[ fbx      ] %s: %d joints x %d frames back through huecap convert, max error %.4f mm\n",
                    c.name.c_str(), back.joint_count(), back.frame_count(), 1000 * worst);
        EXPECT_LT(worst, 1e-3) << c.name;
    }
}

// `huecap convert take.bvh take.fbx` writes exactly what the writer makes of the BVH it reads.
TEST(FbxWriterExternal, ConvertWritesWhatTheWriterWrites) {
    const fs::path dir = test::scratch_dir("fbx_convert");
    write_bvh(test::make_mixed_clip(30, 25.0), dir / "take.bvh");
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                     test::shell_quote((dir / "take.bvh").string()) + " " +
                                     test::shell_quote((dir / "take.fbx").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_file(dir / "take.fbx"), fbx_to_bytes(read_bvh(dir / "take.bvh")));
}

}  // namespace
}  // namespace huecap
