// Rigs made by Blender, read through assimp: the same joint names and world joint positions as
// Blender reports (within 1 mm at several frames), bind pose, skinned meshes and materials.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "blender_rigs.hpp"
#include "huecap/clip.hpp"
#include "huecap/import/animation.hpp"
#include "huecap/error.hpp"
#include "huecap/import/character.hpp"

namespace fs = std::filesystem;
using huecap::test::BlenderArmature;
using huecap::test::BlenderReport;
using huecap::test::worst_frame_error;

namespace {

constexpr double kMillimetre = 1e-3;

// Made once for the whole executable: Blender runs are the slow part.
const std::optional<fs::path>& rigs(std::string& why) {
    static std::string reason;
    static const std::optional<fs::path> dir = huecap::test::make_blender_rigs("all", reason);
    why = reason;
    return dir;
}

#define REQUIRE_RIGS(dir)                                  \
    std::string why_;                                      \
    const auto& dir##_opt = rigs(why_);                    \
    if (!dir##_opt) GTEST_SKIP() << why_;                  \
    const fs::path dir = *dir##_opt

BlenderReport truth(const fs::path& dir, const std::string& key) {
    return huecap::test::read_blender_report(dir / "truth.json", key);
}

// Joint names and parents as Blender has them, whatever the order.
void expect_same_hierarchy(const huecap::Skeleton& s, const BlenderArmature& blender) {
    std::set<std::string> ours, theirs(blender.bones.begin(), blender.bones.end());
    for (const auto& j : s.joints) ours.insert(j.name);
    EXPECT_EQ(ours, theirs);
    for (const auto& j : s.joints) {
        const int b = blender.find(j.name);
        if (b < 0) continue;
        EXPECT_EQ(j.parent == huecap::kNoParent ? std::string() : s.joints[j.parent].name,
                  blender.parents[b])
            << "parent of " << j.name;
    }
}

double worst_rest_error(const huecap::Skeleton& s, const BlenderArmature& blender) {
    const auto p = s.rest_positions();
    double worst = 0;
    for (int j = 0; j < s.joint_count(); ++j)
        if (const int b = blender.find(s.joints[j].name); b >= 0)
            worst = std::max(worst, (p[j] - blender.rest[b]).norm());
    return worst;
}

// `has_rest`: an FBX or Collada file without a skin stores no rest pose (its nodes hold the
// first frame).
void check_motion_file(const fs::path& file, const BlenderArmature& blender, double fps, bool has_rest = true) {
    const huecap::Clip clip = huecap::import_animation(file);
    expect_same_hierarchy(clip.skeleton, blender);
    EXPECT_NEAR(clip.rate, fps, 1e-3 * fps);
    EXPECT_GE(clip.frame_count(), blender.frames.rbegin()->first);
    std::string where;
    const double e = worst_frame_error(clip, blender, 1, where);
    std::cout << file.filename().string() << ": " << clip.joint_count() << " joints, " << clip.frame_count()
              << " frames at " << clip.rate << " Hz, worst joint error " << e / kMillimetre
              << " mm (" << where << ")\n";
    EXPECT_LT(e, kMillimetre) << where;
    if (has_rest) {
        EXPECT_LT(worst_rest_error(clip.skeleton, blender), kMillimetre);
    }
}

TEST(BlenderRigs, BvhTakeExportedAsFbxReadsAsBlenderShowsIt) {
    REQUIRE_RIGS(dir);
    const auto t = truth(dir, "motion");
    ASSERT_EQ(t.armatures.size(), 1u);
    check_motion_file(dir / "motion.fbx", t.armatures[0], t.fps, false);
}

TEST(BlenderRigs, BvhTakeExportedAsGlbReadsAsBlenderShowsIt) {
    REQUIRE_RIGS(dir);
    const auto t = truth(dir, "motion");
    check_motion_file(dir / "motion.glb", t.armatures[0], t.fps);
}

TEST(BlenderRigs, MixamoStyleCharacterAsFbxHasBlendersJointsAndAnimation) {
    REQUIRE_RIGS(dir);
    const auto t = truth(dir, "character");
    check_motion_file(dir / "character.fbx", t.armatures[0], t.fps);
}

TEST(BlenderRigs, MixamoStyleCharacterAsGlbHasBlendersJointsAndAnimation) {
    REQUIRE_RIGS(dir);
    const auto t = truth(dir, "character");
    check_motion_file(dir / "character.glb", t.armatures[0], t.fps);
}

// Collada: Blender writes it when built with OpenCOLLADA (Debian's is).
TEST(BlenderRigs, BvhTakeExportedAsColladaReadsAsBlenderShowsIt) {
    REQUIRE_RIGS(dir);
    if (!fs::exists(dir / "motion.dae")) GTEST_SKIP() << "this Blender has no Collada exporter";
    const auto t = truth(dir, "motion");
    check_motion_file(dir / "motion.dae", t.armatures[0], t.fps, false);  // no skin: no rest pose either
}

TEST(BlenderRigs, MixamoStyleCharacterAsColladaHasBlendersJointsAndAnimation) {
    REQUIRE_RIGS(dir);
    if (!fs::exists(dir / "character.dae")) GTEST_SKIP() << "this Blender has no Collada exporter";
    const auto t = truth(dir, "character");
    check_motion_file(dir / "character.dae", t.armatures[0], t.fps);
}

TEST(BlenderRigs, CharacterBindPoseIsTheAPoseRest) {
    REQUIRE_RIGS(dir);
    const auto t = truth(dir, "character");
    for (const char* name : {"character.fbx", "character.glb", "character.dae"}) {
        if (!fs::exists(dir / name)) continue;
        const huecap::Character c = huecap::import_character(dir / name);
        expect_same_hierarchy(c.skeleton, t.armatures[0]);
        EXPECT_LT(worst_rest_error(c.skeleton, t.armatures[0]), kMillimetre) << name;
        // A-pose: the upper arm points 45 degrees below the horizontal.
        const auto p = c.skeleton.rest_positions();
        const Eigen::Vector3d arm = p[c.skeleton.find("mixamorig:LeftForeArm")] - p[c.skeleton.find("mixamorig:LeftArm")];
        EXPECT_NEAR(std::asin(-arm.normalized().y()) * 180 / M_PI, 45.0, 0.5) << name;
    }
}

TEST(BlenderRigs, CharacterMeshesKeepWeightsColoursAndShape) {
    REQUIRE_RIGS(dir);
    for (const char* name : {"character.fbx", "character.glb", "character.dae"}) {
        if (!fs::exists(dir / name)) continue;
        SCOPED_TRACE(name);
        const huecap::Character c = huecap::import_character(dir / name);
        // The script builds one box (8 corners, 12 triangles) per bone, 22 bones, 3 materials.
        EXPECT_EQ(c.triangle_count(), 22 * 12);
        std::set<std::string> materials;
        for (const auto& m : c.meshes) {
            materials.insert(m.material);
            ASSERT_EQ(m.joints.size(), m.positions.size());
            ASSERT_EQ(m.normals.size(), m.positions.size());
            for (std::size_t v = 0; v < m.positions.size(); ++v) {
                float sum = 0;
                for (int k = 0; k < huecap::kMaxInfluences; ++k) {
                    sum += m.weights[v][k];
                    ASSERT_GE(m.joints[v][k], 0);
                    ASSERT_LT(m.joints[v][k], c.skeleton.joint_count());
                }
                ASSERT_NEAR(sum, 1.0f, 1e-5f);
            }
            for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
            if (m.material == "Shirt") {
                EXPECT_NEAR(m.base_colour.x(), 0.10f, 1e-3f);
                EXPECT_NEAR(m.base_colour.y(), 0.35f, 1e-3f);
                EXPECT_NEAR(m.base_colour.z(), 0.80f, 1e-3f);
            }
        }
        EXPECT_TRUE(materials.count("Skin") && materials.count("Shirt") && materials.count("Trousers"));
        // Box corners where a bone meets its parent share weight 0.6 / 0.4 between the two
        // (counted by position: a corner is a vertex of each of its three flat faces).
        std::set<std::array<long, 3>> shared;
        for (const auto& m : c.meshes)
            for (std::size_t v = 0; v < m.positions.size(); ++v)
                if (std::abs(m.weights[v][0] - 0.6f) < 1e-3f && std::abs(m.weights[v][1] - 0.4f) < 1e-3f &&
                    m.joints[v][0] != m.joints[v][1])
                    shared.insert({std::lround(m.positions[v].x() * 1e4), std::lround(m.positions[v].y() * 1e4),
                                   std::lround(m.positions[v].z() * 1e4)});
        EXPECT_EQ(shared.size(), 21u * 4u);
        // Height: the head box top is near 1.76 m, the toes near the floor.
        float lo = 1e9f, hi = -1e9f;
        for (const auto& m : c.meshes)
            for (const auto& p : m.positions) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
        EXPECT_NEAR(hi, 1.76f, 0.06f);
        EXPECT_NEAR(lo, 0.0f, 0.04f);
    }
}

}  // namespace

namespace {

TEST(BlenderRigs, TruncatedRealFilesFailWithAssimpsReason) {
    REQUIRE_RIGS(dir);
    const auto scratch = huecap::test::scratch_dir("import_truncated");
    for (const char* name : {"character.fbx", "character.glb", "motion.fbx"}) {
        std::ifstream in(dir / name, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (double keep : {0.5, 0.9}) {
            const fs::path cut = scratch / (std::to_string(static_cast<int>(keep * 100)) + "_" + name);
            std::ofstream(cut, std::ios::binary) << bytes.substr(0, static_cast<std::size_t>(keep * bytes.size()));
            try {
                huecap::import_character(cut);
                ADD_FAILURE() << cut << " was read";
            } catch (const huecap::Error& e) {
                const std::string m = e.what();
                EXPECT_NE(m.find(cut.string() + ": assimp cannot read it: "), std::string::npos) << m;
                std::cout << m << "\n";
            }
        }
    }
}

}  // namespace
