// Blender 3.4's FBX importer (headless, its defaults) reads the FBX files huecap writes: every
// joint and End Site within 1 mm of huecap's forward kinematics at several frames, the take's
// rate taken from the FBX time mode and its frame count from the keys. On the CMU walk at
// 120 fps, a Bandai-Namco walk at 30 fps (both a few seconds) and a take `huecap solve` fitted
// to paper15 markers and wrote as FBX, and a family of BVH rigs of every rotation order. Skips
// with a message without Blender. 4 Blender runs.
#include <cstdio>

#include "clip_fixtures.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "solve/synthetic_take.hpp"
#include "support/blender_joints.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

// Blender imports `file` (an FBX of `clip`); checks rate, frame count and every joint.
void expect_blender_matches(const fs::path& file, const Clip& clip) {
    const int n = clip.frame_count();
    const std::vector<int> frames{0, 1, n / 3, n / 2, n - 1};
    const nlohmann::json report = test::blender_heads(file, frames);
    ASSERT_FALSE(report.is_null()) << file;
    EXPECT_EQ(report["importer"], "fbx");
    EXPECT_NEAR(report["rate"].get<double>(), clip.rate, 1e-3 * clip.rate) << file;
    ASSERT_TRUE(report["frame_range"].is_array()) << "no animation imported from " << file;
    EXPECT_NEAR(report["frame_range"][1].get<double>() - report["frame_range"][0].get<double>() + 1, n, 1e-3) << file;
    const test::BlenderMatch m = test::compare_with_blender(report, clip, frames, 1.0, true);
    int ends = 0;
    for (const Joint& j : clip.skeleton.joints) ends += j.end_site ? 1 : 0;
    EXPECT_EQ(m.compared, (clip.joint_count() + ends) * static_cast<int>(frames.size()));
    std::printf("[ blender  ] %s: %d frames at %g fps, %d joint positions, max error %.4f mm\n",
                file.filename().string().c_str(), n, report["rate"].get<double>(), m.compared, 1000 * m.max_error_m);
}

TEST(BlenderFbx, ImportsTheCmuWalkAt120Fps) {
    HUECAP_REQUIRE_BLENDER("Blender FBX import checks");
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    BvhReadOptions o;
    o.scale = *metres_per_unit("cmu");
    const Clip clip = test::first_frames(read_bvh(bvh, o), 360);  // 3 s
    ASSERT_EQ(clip.rate, 120.0);
    const fs::path file = test::scratch_dir("blender_fbx_cmu") / "cmu_131_01.fbx";
    write_fbx(clip, file);
    expect_blender_matches(file, clip);
}

TEST(BlenderFbx, ImportsABandaiNamcoWalkAt30Fps) {
    HUECAP_REQUIRE_BLENDER("Blender FBX import checks");
    HUECAP_REQUIRE_DATA(bvh, "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh");
    BvhReadOptions o;
    o.scale = 0.01;  // the Bandai-Namco files are in centimetres
    const Clip clip = read_bvh(bvh, o);
    const fs::path file = test::scratch_dir("blender_fbx_bandai") / "bandai_walk.fbx";
    write_fbx(clip, file);
    expect_blender_matches(file, clip);
}

// A family of BVH rigs whose joints use all six rotation orders (make_rotation_order_clip),
// read by huecap's BVH reader and written as FBX: Blender, reading each joint's RotationOrder,
// puts every joint where huecap's forward kinematics does. All six in one Blender process.
TEST(BlenderFbx, ImportsBvhRigsOfEveryRotationOrder) {
    HUECAP_REQUIRE_BLENDER("Blender FBX import checks");
    const fs::path dir = test::scratch_dir("blender_fbx_orders");
    std::vector<Clip> clips;
    std::vector<fs::path> files;
    for (int v = 0; v < 6; ++v) {
        const fs::path bvh = dir / ("orders_" + std::to_string(v) + ".bvh");
        write_bvh(test::make_rotation_order_clip(v, 30, 30.0), bvh);
        clips.push_back(read_bvh(bvh));
        files.push_back(dir / ("orders_" + std::to_string(v) + ".fbx"));
        write_fbx(clips.back(), files.back());
    }
    const std::vector<int> frames{0, 9, 17, 29};
    const auto reports = test::blender_reports(files, frames);
    ASSERT_EQ(reports.size(), files.size());
    for (std::size_t i = 0; i < files.size(); ++i) {
        SCOPED_TRACE(files[i].filename().string());
        const test::BlenderMatch m = test::compare_with_blender(reports[i], clips[i], frames, 1.0, true);
        EXPECT_EQ(m.compared, (clips[i].joint_count() + 2) * static_cast<int>(frames.size()));
        std::printf("[ blender  ] %s: %d joint positions, max error %.4f mm\n", files[i].filename().string().c_str(),
                    m.compared, 1000 * m.max_error_m);
    }
}

// A paper15 take through the whole solve command: markers -> `huecap solve -o take.fbx -o take.bvh`;
// Blender's view of the FBX must match the forward kinematics of the solved take (its BVH).
TEST(BlenderFbx, ImportsASolvedPaper15Take) {
    HUECAP_REQUIRE_BLENDER("Blender FBX import checks");
    const fs::path dir = test::scratch_dir("blender_fbx_paper15");
    const Clip truth = test::synthetic_clip(find_skeleton_template("paper15"), 90, 30.0, 7);
    write_trc(test::joints_as_markers(truth), dir / "markers.trc");
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " solve " +
                                     test::shell_quote((dir / "markers.trc").string()) + " --skeleton paper15 -q -o " +
                                     test::shell_quote((dir / "take.fbx").string()) + " -o " +
                                     test::shell_quote((dir / "take.bvh").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Clip solved = read_bvh(dir / "take.bvh");
    ASSERT_EQ(solved.frame_count(), 90);
    expect_blender_matches(dir / "take.fbx", solved);
}

}  // namespace
}  // namespace huecap
