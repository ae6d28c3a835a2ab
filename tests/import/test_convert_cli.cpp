// `huecap convert motion.fbx out.bvh` and `out.glb`, judged by Blender: its import of each output
// matches its import of the FBX within 1 mm per joint at every frame. Also `huecap info` on an
// FBX, `--onto` through the CLI, and broken input as a clean error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "blender_rigs.hpp"

namespace fs = std::filesystem;
using huecap::test::BlenderArmature;
using huecap::test::BlenderReport;
using huecap::test::run_command;
using huecap::test::shell_quote;

namespace {

struct Converted {
    fs::path dir;
    std::string log;
    BlenderReport fbx, bvh, glb;
};

std::string huecap_cmd(const std::string& args) { return shell_quote(huecap::test::huecap_exe().string()) + " " + args; }

const Converted* converted(std::string& why) {
    static std::string reason;
    static const std::optional<Converted> c = []() -> std::optional<Converted> {
        const auto rigs = huecap::test::make_blender_rigs("motion", reason);
        if (!rigs) return std::nullopt;
        Converted out;
        // huecap's outputs and Blender's imports of them, remade when huecap or the rigs change.
        const auto made = huecap::test::cached_folder(
            "convert_check", {huecap::test::huecap_exe(), *rigs / "motion.fbx", huecap::test::scripts_dir() / "blender_make_rigs.py"},
            [&](const fs::path& dir) {
                const fs::path fbx = *rigs / "motion.fbx", bvh = dir / "out.bvh", glb = dir / "out.glb";
                for (const auto& target : {bvh, glb}) {
                    const auto r = run_command(huecap_cmd("convert " + shell_quote(fbx.string()) + " " + shell_quote(target.string())));
                    out.log += r.output;
                    if (r.exit_code != 0) {
                        reason = "huecap convert failed: " + r.output;
                        return false;
                    }
                }
                const auto r = run_command(huecap::test::blender_command(
                    "dump " + shell_quote((dir / "dump.json").string()) + " --fps 120 " + shell_quote(fbx.string()) + " " +
                    shell_quote(bvh.string()) + " " + shell_quote(glb.string())));
                if (r.exit_code != 0 || !fs::exists(dir / "dump.json")) {
                    reason = "Blender could not import the outputs: " + r.output;
                    return false;
                }
                return true;
            });
        if (!made) {
            ADD_FAILURE() << reason;
            return std::nullopt;
        }
        out.dir = *rigs;
        const fs::path fbx = *rigs / "motion.fbx", bvh = *made / "out.bvh", glb = *made / "out.glb";
        const fs::path dump = *made / "dump.json";
        out.fbx = huecap::test::read_blender_report(dump, fbx.filename().string());
        out.bvh = huecap::test::read_blender_report(dump, bvh.filename().string());
        out.glb = huecap::test::read_blender_report(dump, glb.filename().string());
        return out;
    }();
    why = reason;
    return c ? &*c : nullptr;
}

#define REQUIRE_CONVERTED(c)               \
    std::string why_;                      \
    const Converted* c = converted(why_);  \
    if (!c) GTEST_SKIP() << why_

// Frame k after each import's first frame is the same take frame (Blender starts an FBX take at
// frame 2, a BVH at frame 1).
void expect_same_motion(const BlenderReport& reference, const BlenderReport& other, const std::string& what) {
    ASSERT_EQ(reference.armatures.size(), 1u);
    ASSERT_EQ(other.armatures.size(), 1u) << what;
    const BlenderArmature& a = reference.armatures[0];
    const BlenderArmature& b = other.armatures[0];
    std::set<std::string> na(a.bones.begin(), a.bones.end()), nb(b.bones.begin(), b.bones.end());
    EXPECT_EQ(na, nb) << what;
    ASSERT_EQ(reference.frame_end - reference.frame_start, other.frame_end - other.frame_start) << what;
    double worst = 0;
    std::string where;
    for (int k = 0; k <= reference.frame_end - reference.frame_start; ++k) {
        const auto& pa = a.frames.at(reference.frame_start + k);
        const auto& pb = b.frames.at(other.frame_start + k);
        for (std::size_t i = 0; i < a.bones.size(); ++i) {
            const int j = b.find(a.bones[i]);
            if (j < 0) continue;
            const double e = (pa[i] - pb[j]).norm();
            if (e > worst) worst = e, where = a.bones[i] + " at take frame " + std::to_string(k + 1);
        }
    }
    std::cout << what << ": " << a.bones.size() << " bones, " << reference.frame_end - reference.frame_start + 1
              << " frames, worst difference from Blender's FBX import " << worst * 1000 << " mm (" << where << ")\n";
    EXPECT_LT(worst, 1e-3) << what << ": " << where;
}

TEST(ConvertCli, FbxToBvhMatchesBlendersImportOfTheFbx) {
    REQUIRE_CONVERTED(c);
    expect_same_motion(c->fbx, c->bvh, "out.bvh");
}

TEST(ConvertCli, FbxToGlbMatchesBlendersImportOfTheFbx) {
    REQUIRE_CONVERTED(c);
    expect_same_motion(c->fbx, c->glb, "out.glb");
}

TEST(ConvertCli, InfoDescribesAnFbx) {
    REQUIRE_CONVERTED(c);
    const auto r = run_command(huecap_cmd("info --json " + shell_quote((c->dir / "motion.fbx").string())));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["format"], "fbx");
    EXPECT_EQ(j["joints"], 31);
    EXPECT_EQ(j["frames"], 240);
    EXPECT_EQ(j["rate"], 120.0);
}

TEST(ConvertCli, BrokenInputIsACleanError) {
    const auto dir = huecap::test::scratch_dir("convert_broken");
    { std::ofstream(dir / "broken.fbx") << "Kaydara FBX Binary  \0 not really"; }
    const auto r = run_command(huecap_cmd("convert " + shell_quote((dir / "broken.fbx").string()) + " " +
                                          shell_quote((dir / "out.bvh").string())));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("huecap: error: " + (dir / "broken.fbx").string() + ": assimp cannot read it: "),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.bvh"));
}

TEST(ConvertCli, OntoNeedsAReadableRigAndMap) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const auto dir = huecap::test::scratch_dir("convert_onto_errors");
    { std::ofstream(dir / "map.json") << "{\"joints\": "; }
    { std::ofstream(dir / "rig.fbx") << "nothing"; }
    const auto r = run_command(huecap_cmd("convert " + shell_quote(bvh.string()) + " " + shell_quote((dir / "o.bvh").string()) +
                                          " --onto " + shell_quote((dir / "rig.fbx").string())));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("rig.fbx: assimp cannot read it"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "o.bvh"));
}

}  // namespace
