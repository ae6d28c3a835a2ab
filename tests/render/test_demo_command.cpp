// huecap demo from the command line, as a newcomer runs it: every output is there and opens in
// the tools it is for (the GLB passes the Khronos validator, Blender imports the BVH and the GLB
// with the joints where huecap put them, the preview decodes), and the accuracy table is printed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "huecap/clip.hpp"
#include "huecap/io/read.hpp"
#include "support/blender_joints.hpp"
#include "support/test_support.hpp"

namespace {

using huecap::test::huecap_exe;
using huecap::test::run_command;
using huecap::test::shell_quote;
namespace fs = std::filesystem;

// The number on the table line that starts with `label`, NaN when there is none.
double table_value(const std::string& output, const std::string& label) {
    const std::regex line("  " + label + " +([-0-9.]+)");
    std::smatch m;
    return std::regex_search(output, m, line) ? std::stod(m[1]) : std::nan("");
}

TEST(DemoCommand, WritesFilesThatBlenderAndTheValidatorAcceptAndPrintsTheAccuracy) {
    const fs::path dir = huecap::test::scratch_dir("demo_command");
    const auto r = run_command(shell_quote(huecap_exe().string()) + " demo --seconds 1.5 -o " + shell_quote(dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* file : {"take/left.mp4", "take/right.mp4", "take/rig.json", "take/truth_markers.trc", "take/truth.bvh",
                             "take/markers.trc", "walk.bvh", "walk.glb", "bend_angles.csv", "preview.mp4", "contact_sheet.png"})
        EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;

    // The table: marker error within 1.5x the depth resolution (the paper rig at 4-8 m), and
    // every figure a number.
    const double resolution = table_value(r.output, "depth resolution at that depth \\(eq. 11\\)");
    const double marker_rms = table_value(r.output, "3-D marker RMS error");
    EXPECT_GT(resolution, 50.0) << r.output;
    EXPECT_LT(marker_rms, 1.5 * resolution) << r.output;
    for (const char* label : {"joint position RMS error \\(solved skeleton\\)", "knee flexion RMS error", "elbow flexion RMS error"})
        EXPECT_TRUE(std::isfinite(table_value(r.output, label))) << label << "\n" << r.output;
    EXPECT_LT(table_value(r.output, "knee flexion RMS error"), 15.0) << r.output;

    // One preview frame per solved frame.
    const huecap::Clip clip = huecap::read_motion(dir / "walk.bvh");
    EXPECT_GE(clip.frame_count(), 45);
    const auto probe = run_command("ffprobe -v error -count_frames -show_entries stream=nb_read_frames,pix_fmt -of default=nw=1 " +
                                   shell_quote((dir / "preview.mp4").string()));
    EXPECT_NE(probe.output.find("nb_read_frames=" + std::to_string(clip.frame_count())), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("pix_fmt=yuv420p"), std::string::npos) << probe.output;

    const auto v = run_command("node " + shell_quote((huecap::test::scripts_dir() / "validate_gltf.mjs").string()) + " " +
                               shell_quote((dir / "walk.glb").string()));
    EXPECT_EQ(v.exit_code, 0) << v.output;

    if (!huecap::test::have_blender()) {
        std::printf("blender not installed: import check skipped\n");
        return;
    }
    const std::vector<int> frames{0, clip.frame_count() / 2};
    for (const fs::path& file : {dir / "walk.bvh", dir / "walk.glb"}) {
        const auto m = huecap::test::compare_with_blender(huecap::test::blender_heads(file, frames), clip, frames);
        EXPECT_EQ(m.compared, 2 * clip.joint_count()) << file;
        EXPECT_LT(m.max_error_m, 1e-3) << file;
    }
}

}  // namespace
