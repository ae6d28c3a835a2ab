// Frame rates from the file: FBX files Blender makes from real takes at 120 (CMU 131_01), 30
// (a Bandai-Namco take), 24, 25, 29.97 and 60 frames per second keep their frame count and
// rate, and every joint lands within 1 mm of where Blender itself puts it. Blender runs once
// for all rates (a few seconds of each take); the table of rates is printed.
#include <gtest/gtest.h>

#include <cstdio>

#include "blender_rigs.hpp"
#include "huecap/error.hpp"
#include "huecap/import/animation.hpp"

namespace fs = std::filesystem;

namespace {

struct RateCase {
    const char* name;
    double fps;
    const char* scale;  // Blender's global_scale for the BVH import
    int frames;
    const char* bvh;
};

// A few seconds of each take, so that the Blender part stays short.
const RateCase kCases[] = {
    {"cmu120", 120.0, "0.05644", 360, "bvh/cmu_131_01.bvh"},
    {"bandai30", 30.0, "0.01", 90, "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh"},
    {"r24", 24.0, "0.05644", 72, "bvh/cmu_131_01.bvh"},
    {"r25", 25.0, "0.05644", 75, "bvh/cmu_131_01.bvh"},
    {"r2997", 30000.0 / 1001, "0.05644", 90, "bvh/cmu_131_01.bvh"},
    {"r60", 60.0, "0.05644", 180, "bvh/cmu_131_01.bvh"},
};

std::optional<fs::path> fbx_rates(std::string& why) {
    static std::string reason;
    static const std::optional<fs::path> dir = [&]() -> std::optional<fs::path> {
        using namespace huecap::test;
        if (!blender_available()) {
            reason = "blender is not installed (scripts/setup.sh installs it): FBX rate files skipped";
            return std::nullopt;
        }
        if (!shared_data_dir()) {
            reason = "shared data not found: set HUECAP_DATA";
            return std::nullopt;
        }
        std::vector<fs::path> inputs{scripts_dir() / "blender_make_rigs.py"};
        std::string specs;
        for (const RateCase& c : kCases) {
            const fs::path bvh = *shared_data_dir() / c.bvh;
            if (!fs::exists(bvh)) {
                reason = "shared data lacks " + std::string(c.bvh);
                return std::nullopt;
            }
            inputs.push_back(bvh);
            char fps[32];
            std::snprintf(fps, sizeof fps, "%.6f", c.fps);
            specs += " " + shell_quote(std::string(c.name) + ":" + fps + ":" + c.scale + ":" + std::to_string(c.frames) +
                                       ":" + bvh.string());
        }
        return cached_folder("blender_fbx_rates", inputs, [&](const fs::path& out) {
            const auto r = run_command(blender_command("rates " + shell_quote(out.string()) + specs));
            if (r.exit_code != 0 || !fs::exists(out / "truth.json")) {
                reason = "blender_make_rigs.py rates failed (exit " + std::to_string(r.exit_code) + "):\n" + r.output;
                return false;
            }
            return true;
        });
    }();
    why = reason;
    return dir;
}

}  // namespace

TEST(FbxFrameRates, BlenderFbxKeepsFrameCountRateAndJoints) {
    std::string why;
    const auto dir = fbx_rates(why);
    if (!dir) GTEST_SKIP() << why;
    std::printf("\n%-9s %9s %10s %8s %8s %12s\n", "file", "Blender", "huecap", "frames", "Blender", "worst joint");
    for (const RateCase& c : kCases) {
        const huecap::test::BlenderReport truth = huecap::test::read_blender_report(*dir / "truth.json", c.name);
        ASSERT_EQ(truth.armatures.size(), 1u) << c.name;
        std::vector<std::string> notes;
        huecap::AnimationImportOptions options;
        options.warnings = &notes;
        const huecap::Clip clip = huecap::import_animation(*dir / (std::string(c.name) + ".fbx"), options);
        const int blender_frames = truth.frame_end - truth.frame_start + 1;
        std::string where;
        const double worst = huecap::test::worst_frame_error(clip, truth.armatures[0], truth.frame_start, where);
        std::printf("%-9s %9.4f %10.5f %8d %8d %9.4f mm  %s\n", c.name, truth.fps, clip.rate, clip.frame_count(),
                    blender_frames, worst * 1000, where.c_str());
        EXPECT_NEAR(clip.rate, c.fps, 1e-6 * c.fps) << c.name;
        EXPECT_NEAR(truth.fps, c.fps, 1e-6 * c.fps) << c.name;
        EXPECT_EQ(clip.frame_count(), blender_frames) << c.name;
        EXPECT_EQ(clip.frame_count(), c.frames) << c.name;
        EXPECT_LT(worst, 1e-3) << c.name << ": " << where;
        EXPECT_TRUE(notes.empty()) << c.name << ": " << notes.front();
    }
}

// A rate given by the user wins over the file's, and the frame count follows it.
TEST(FbxFrameRates, AGivenRateResamplesTheTake) {
    std::string why;
    const auto dir = fbx_rates(why);
    if (!dir) GTEST_SKIP() << why;
    huecap::AnimationImportOptions options;
    options.rate = 40;
    const huecap::Clip clip = huecap::import_animation(*dir / "cmu120.fbx", options);
    EXPECT_DOUBLE_EQ(clip.rate, 40.0);
    EXPECT_EQ(clip.frame_count(), 121);  // 359 / 120 s at 40 Hz is 119.7 steps: 120, plus the first
}
