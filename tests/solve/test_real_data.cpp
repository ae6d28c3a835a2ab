// Real marker data through `huecap solve`: CMU 41-marker takes, a Plug-in Gait walk and an
// OpenSim gait2392 walk give BVH and GLB that Blender imports where the solve put the joints,
// a mean residual under 15 mm, fixed bone lengths, and for the walks a knee flexion within
// 0..80 degrees with one clear swing peak per stride.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/io/read.hpp"
#include "support/blender_joints.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

struct Case {
    const char* file;
    const char* marker_set;
    const char* static_trial;  // or nullptr
    bool walk;
};

struct Outputs {
    fs::path bvh, glb, angles, report;
    nlohmann::json json;
};

Outputs solve(const fs::path& data, const Case& c, const std::string& name) {
    const fs::path dir = test::scratch_dir("solve_real_" + name);
    Outputs o{dir / (name + ".bvh"), dir / (name + ".glb"), dir / (name + "_angles.csv"), dir / (name + "_report.json"), {}};
    std::string cmd = test::shell_quote(test::huecap_exe().string()) + " solve " + test::shell_quote((data / c.file).string()) +
                      " --markerset " + c.marker_set + " -o " + test::shell_quote(o.bvh.string()) + " -o " +
                      test::shell_quote(o.glb.string()) + " --angles " + test::shell_quote(o.angles.string()) +
                      " --report " + test::shell_quote(o.report.string());
    if (c.static_trial) cmd += " --calibrate " + test::shell_quote((data / c.static_trial).string());
    const auto r = test::run_command(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("residual mean"), std::string::npos) << r.output;
    if (fs::exists(o.report)) o.json = nlohmann::json::parse(read_file(o.report));
    return o;
}

// Columns of the angles CSV by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
    std::map<std::string, std::vector<double>> out;
    std::istringstream in(read_file(path));
    std::string line, cell;
    std::vector<std::string> names;
    std::getline(in, line);
    for (std::istringstream h(line); std::getline(h, cell, ',');) names.push_back(cell);
    while (std::getline(in, line)) {
        std::istringstream row(line);
        for (std::size_t k = 0; std::getline(row, cell, ','); ++k) out[names.at(k)].push_back(std::stod(cell));
    }
    return out;
}

// Local maxima standing at least `prominence` above the lowest value on each side up to the
// next higher value (or the ends): the clear peaks of a curve.
std::vector<int> clear_peaks(const std::vector<double>& v, double prominence) {
    std::vector<int> peaks;
    const int n = static_cast<int>(v.size());
    for (int i = 1; i + 1 < n; ++i) {
        if (!(v[i] >= v[i - 1] && v[i] > v[i + 1])) continue;
        double left = v[i], right = v[i];
        for (int k = i - 1; k >= 0 && v[k] <= v[i]; --k) left = std::min(left, v[k]);
        for (int k = i + 1; k < n && v[k] <= v[i]; ++k) right = std::min(right, v[k]);
        if (v[i] - std::max(left, right) >= prominence) peaks.push_back(i);
    }
    return peaks;
}

void check(const Case& c, const std::string& name) {
    HUECAP_REQUIRE_DATA(data_file, c.file);
    const fs::path data = data_file.parent_path().parent_path();
    const MarkerSequence markers = read_markers(data_file);
    const Outputs o = solve(data, c, name);
    ASSERT_FALSE(o.json.is_null());
    EXPECT_EQ(o.json["frames"].get<int>(), markers.frame_count());
    EXPECT_EQ(o.json["solved_frames"].get<int>(), markers.frame_count());
    const double mean = o.json["mean_residual_mm"];
    std::printf("%s with %s: mean residual %.2f mm, max %.2f mm over %d frames\n", c.file, c.marker_set, mean,
                o.json["max_residual_mm"].get<double>(), markers.frame_count());
    EXPECT_LT(mean, 15.0);
    EXPECT_GT(mean, 0.0);
    EXPECT_TRUE(o.json.contains("joints") && o.json.contains("per_marker") && o.json.contains("gaps") &&
                o.json.contains("bone_lengths_m"));

    // Bone lengths stay fixed through the take (read back from the BVH).
    const Clip clip = read_motion(o.bvh);
    ASSERT_EQ(clip.frame_count(), markers.frame_count());
    double worst_spread_mm = 0;
    std::vector<double> lo(clip.joint_count(), 1e9), hi(clip.joint_count(), -1e9);
    for (int f = 0; f < clip.frame_count(); ++f) {
        const auto p = world_positions(clip, f);
        for (int j = 1; j < clip.joint_count(); ++j) {
            const double d = (p[j] - p[clip.skeleton.joints[j].parent]).norm();
            lo[j] = std::min(lo[j], d), hi[j] = std::max(hi[j], d);
        }
    }
    for (int j = 1; j < clip.joint_count(); ++j) worst_spread_mm = std::max(worst_spread_mm, (hi[j] - lo[j]) * 1000);
    EXPECT_LT(worst_spread_mm, 1.0);

    if (c.walk) {
        const auto angles = read_csv(o.angles);
        for (const char* knee : {"l_knee_flexion", "r_knee_flexion"}) {
            const auto& v = angles.at(knee);
            ASSERT_EQ(static_cast<int>(v.size()), markers.frame_count());
            for (double a : v) {
                EXPECT_GE(a, 0.0) << knee;
                EXPECT_LE(a, 80.0) << knee;
            }
            // Swing peaks: at least two, a stride (0.8 .. 1.6 s) apart, nothing as clear between.
            const auto peaks = clear_peaks(v, 25.0);
            EXPECT_GE(peaks.size(), 2u) << knee;
            for (std::size_t k = 1; k < peaks.size(); ++k) {
                const double stride_s = (peaks[k] - peaks[k - 1]) / markers.rate;
                EXPECT_GT(stride_s, 0.8) << knee;
                EXPECT_LT(stride_s, 1.6) << knee;
            }
        }
    }

    // The GLB passes the Khronos validator.
    const auto v = test::run_command("node " + test::shell_quote((test::scripts_dir() / "validate_gltf.mjs").string()) +
                                     " " + test::shell_quote(o.glb.string()));
    EXPECT_EQ(v.exit_code, 0) << v.output;

    // Blender imports both where the solve put the joints.
    if (!test::have_blender()) {
        std::printf("blender not installed: import check skipped\n");
        return;
    }
    const std::vector<int> frames{0, clip.frame_count() / 2};
    for (const fs::path& file : {o.bvh, o.glb}) {
        const test::BlenderMatch m = test::compare_with_blender(test::blender_heads(file, frames), clip, frames);
        EXPECT_EQ(m.compared, 2 * clip.joint_count()) << file;
        EXPECT_LT(m.max_error_m, 1e-3) << file;
    }
}

}  // namespace

TEST(RealData, Cmu85_02WithCmu41) { check({"c3d/cmu_85_02.c3d", "cmu41", nullptr, false}, "cmu_85_02"); }
TEST(RealData, MotekTPoseWithCmu41) { check({"trc/motek_T_pose_cmu41.trc", "cmu41", nullptr, false}, "motek_tpose"); }
TEST(RealData, PlugInGaitWalk) { check({"c3d/PiG_Motion-FlatFoot-Full.c3d", "plugin-gait", nullptr, true}, "pig_walk"); }
TEST(RealData, OpenSimGait2392Walk) {
    check({"trc/subject01_walk1.trc", "opensim-gait2392", "trc/subject01_static.trc", true}, "opensim_walk");
}
