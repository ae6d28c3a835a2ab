// huecap render and huecap synth from the command line: outputs that decode, clear errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_support.hpp"

namespace {

using huecap::test::huecap_exe;
using huecap::test::run_command;
using huecap::test::shell_quote;
namespace fs = std::filesystem;

TEST(RenderCli, WritesPngFramesAndAVideoOfABuiltinMotion) {
    const fs::path dir = huecap::test::scratch_dir("render_cli");
    const auto r = run_command(shell_quote(huecap_exe().string()) + " render builtin:squat --size 160x120 --last 5 -o " +
                               shell_quote((dir / "frames").string()) + " --video " + shell_quote((dir / "squat.mp4").string()) +
                               " --angles l_knee_flexion --trails l_wrist");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000001.png"));
    EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000006.png"));
    EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000007.png"));
    const auto probe = run_command("ffprobe -v error -count_frames -show_entries stream=nb_read_frames,pix_fmt,width -of default=nw=1 " +
                                   shell_quote((dir / "squat.mp4").string()));
    EXPECT_NE(probe.output.find("nb_read_frames=6"), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("pix_fmt=yuv420p"), std::string::npos) << probe.output;
}

TEST(RenderCli, BadInputFailsWithAMessageAndNoOutput) {
    const fs::path dir = huecap::test::scratch_dir("render_cli_bad");
    auto r = run_command(shell_quote(huecap_exe().string()) + " render builtin:moonwalk --video " +
                         shell_quote((dir / "x.mp4").string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("huecap: error: unknown built-in motion 'moonwalk'"), std::string::npos) << r.output;
    r = run_command(shell_quote(huecap_exe().string()) + " render builtin:walk --size 161x120 --video " +
                    shell_quote((dir / "x.mp4").string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("even width and height"), std::string::npos) << r.output;
    r = run_command(shell_quote(huecap_exe().string()) + " synth builtin:walk --angles x -o " + shell_quote((dir / "t").string()));
    EXPECT_NE(r.exit_code, 0);
    r = run_command(shell_quote(huecap_exe().string()) + " render builtin:walk --trails nose --video " +
                    shell_quote((dir / "x.mp4").string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no joint or marker 'nose'"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
