// Every C3D and TRC recording in the shared data solves with no marker set and no skeleton named:
// a shipped set is matched by its markers' names, or a skeleton is inferred from the markers'
// motion. Mean residual under 20 mm with a shipped set, under 30 mm with an inferred skeleton;
// the choice is the one expected for the files huecap knows, and the table is printed.
#include <gtest/gtest.h>

#include <map>

#include "huecap/atomic_file.hpp"
#include "huecap/io/read.hpp"
#include "huecap/solve/marker_set_choice.hpp"
#include "huecap/solve/solve.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

TEST(AnyMarkerFile, EveryRecordingSolvesWithoutBeingTold) {
    HUECAP_REQUIRE_DATA(c3d_dir, "c3d");
    const fs::path data = c3d_dir.parent_path();
    // What each known recording should be solved with ("inferred": no set fits).
    const std::map<std::string, std::string> expected = {
        {"PiG_Calibration-FlatFoot-Full.c3d", "plugin-gait"}, {"PiG_Motion-FlatFoot-Full.c3d", "plugin-gait"},
        {"cmu_85_02.c3d", "cmu41"}, {"optitrack_mocap36.c3d", "optitrack-skeleton"},
        {"qualisys_55markers.c3d", "isb-qualisys"}, {"motek_T_pose_cmu41.trc", "cmu41"},
        {"subject01_static.trc", "opensim-gait2392"}, {"subject01_walk1.trc", "opensim-gait2392"},
        {"Eb015pi.c3d", "inferred"}, {"Eb015pr.c3d", "inferred"}, {"Eb015si.c3d", "inferred"},
        {"Eb015sr.c3d", "inferred"}, {"Eb015vi.c3d", "inferred"}, {"Eb015vr.c3d", "inferred"}};
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(data)) {
        const std::string ext = lower_extension(e.path());
        if (ext == ".c3d" || ext == ".trc") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 14u);
    std::printf("| file | solved with | frames solved | mean / max residual mm | joints posed | not defined |\n");
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        const MarkerSequence markers = read_markers(file);
        AutomaticMarkerSet chosen;
        ASSERT_NO_THROW(chosen = choose_or_infer_marker_set(markers));
        const std::string name = file.filename().string();
        if (expected.count(name)) EXPECT_EQ(chosen.inferred ? "inferred" : chosen.set.name, expected.at(name));
        SolveResult r;
        ASSERT_NO_THROW(r = solve_markers(markers, chosen.set, chosen.skeleton));
        std::printf("| %s | %s | %d/%d | %.1f / %.1f | %zu | %zu |\n", name.c_str(),
                    chosen.inferred ? ("inferred: " + chosen.inferred->summary).c_str() : chosen.set.name.c_str(),
                    r.report.solved_frames, r.report.frames, r.report.mean_residual_mm, r.report.max_residual_mm,
                    r.report.posed_joints.size(), r.report.undefined_joints.size());
        EXPECT_GT(r.report.solved_frames, r.report.frames / 2);
        EXPECT_GT(r.report.mean_residual_mm, 0.0);
        EXPECT_LT(r.report.mean_residual_mm, chosen.inferred ? 30.0 : 20.0);
        EXPECT_GE(r.report.posed_joints.size(), 6u);
    }
}

// Through the CLI: an inferred skeleton is said so, saved with --save-markerset, and the saved
// set solves the take again by name, to the same residual.
TEST(AnyMarkerFile, InferredSetIsSavedAndReused) {
    HUECAP_REQUIRE_DATA(take, "c3d/c3d.org_sample01/Eb015pr.c3d");
    const fs::path dir = test::scratch_dir("any_marker_file_saved");
    const std::string exe = test::shell_quote(test::huecap_exe().string());
    auto r = test::run_command(exe + " solve " + test::shell_quote(take.string()) + " -o " + test::shell_quote((dir / "a.bvh").string()) +
                               " --save-markerset " + test::shell_quote((dir / "walk.json").string()) + " --report " +
                               test::shell_quote((dir / "a.json").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("no shipped marker set fits: skeleton inferred from the markers' motion"), std::string::npos) << r.output;
    ASSERT_TRUE(fs::exists(dir / "walk.json"));
    ASSERT_TRUE(fs::exists(dir / "walk.skeleton.json"));
    r = test::run_command(exe + " solve " + test::shell_quote(take.string()) + " -o " + test::shell_quote((dir / "b.bvh").string()) +
                          " --markerset " + test::shell_quote((dir / "walk.json").string()) + " --report " +
                          test::shell_quote((dir / "b.json").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto first = read_file(dir / "a.json"), second = read_file(dir / "b.json");
    auto residual = [](const std::string& json) {
        const auto at = json.find("\"mean_residual_mm\": ");
        return at == std::string::npos ? -1.0 : std::stod(json.substr(at + 20));
    };
    EXPECT_GT(residual(first), 0.0);
    EXPECT_NEAR(residual(first), residual(second), 1e-6);
    EXPECT_NE(first.find("\"marker_set_choice\": \"inferred from the markers' motion"), std::string::npos);
    EXPECT_NE(first.find("\"posed_joints\""), std::string::npos);
}

// OpenSim's walk lacks the knee and ankle markers its static trial had: without the static trial
// the knees and ankles come from the take's motion (the centre of rotation between the thigh,
// shank and foot clusters), close to where the static trial puts them.
TEST(AnyMarkerFile, KneesAndAnklesFromMotionWithoutAStaticTrial) {
    HUECAP_REQUIRE_DATA(walk_file, "trc/subject01_walk1.trc");
    const fs::path static_file = walk_file.parent_path() / "subject01_static.trc";
    const MarkerSequence walk = read_markers(walk_file), still = read_markers(static_file);
    const MarkerSet set = find_marker_set("opensim-gait2392");
    const SkeletonTemplate skeleton = find_skeleton_template(set.default_skeleton);
    const SolveResult from_motion = solve_markers(walk, set, skeleton);
    const SolveResult from_static = solve_markers(walk, set, skeleton, {}, &still);
    EXPECT_TRUE(from_motion.report.undefined_joints.empty());
    EXPECT_LT(from_motion.report.mean_residual_mm, 20.0);
    for (const char* name : {"l_knee", "r_knee", "l_ankle", "r_ankle"}) {
        const int j = skeleton.skeleton.find(name);
        ASSERT_TRUE(from_motion.targets.targeted(j)) << name;
        double sum = 0;
        int n = 0;
        for (int f = 0; f < walk.frame_count(); ++f)
            if (from_motion.targets.has(f, j) && from_static.targets.has(f, j))
                sum += (from_motion.targets.at(f, j) - from_static.targets.at(f, j)).norm(), ++n;
        ASSERT_GT(n, walk.frame_count() / 2);
        std::printf("%s from the motion: %.1f mm from where the static trial puts it\n", name, 1000 * sum / n);
        EXPECT_LT(1000 * sum / n, 45.0) << name;  // measured 22-41 mm: a functional centre is not the epicondyles' midpoint
    }
}
