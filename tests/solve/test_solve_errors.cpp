// Bad input to `huecap solve`: clear errors naming what is missing, exit code 1, no output file.
#include <gtest/gtest.h>

#include "huecap/atomic_file.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "support/test_support.hpp"
#include "synthetic_take.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) { return test::shell_quote(p.string()); }

// A short paper15 take written as TRC.
fs::path paper15_take(const fs::path& dir, const std::function<void(MarkerSequence&)>& edit = {}) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    MarkerSequence m = test::joints_as_markers(test::synthetic_clip(t, 60, 30, 1));
    if (edit) edit(m);
    const fs::path file = dir / "take.trc";
    write_trc(m, file);
    return file;
}

test::CommandResult solve(const std::string& args) {
    return test::run_command(q(test::huecap_exe()) + " solve " + args);
}

}  // namespace

TEST(SolveErrors, MarkersTheSetNeedsAreNamed) {
    const fs::path dir = test::scratch_dir("solve_err_names");
    const fs::path take = paper15_take(dir, [](MarkerSequence& m) {
        m.names[m.find("l_knee")] = "LKNE";  // renamed: the set's l_knee marker is absent
    });
    // The rest of the body still solves; the warning names the marker the knee lacks.
    auto r = solve(q(take) + " --markerset paper15 -o " + q(dir / "out.bvh"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("huecap: warning:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("joint l_knee needs l_knee"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "out.bvh"));
    // Nothing the set knows: refused, naming what it needs.
    const fs::path none = paper15_take(dir, [](MarkerSequence& m) {
        for (auto& n : m.names) n = "M" + n;
    });
    r = solve(q(none) + " --markerset paper15 -o " + q(dir / "none.bvh"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("huecap: error:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("defines no joint from this file's markers"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("joint l_knee needs l_knee"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "none.bvh"));
}

TEST(SolveErrors, MarkersMatchingNoJointOfABvhSkeleton) {
    const fs::path dir = test::scratch_dir("solve_err_bvh_names");
    const fs::path take = paper15_take(dir, [](MarkerSequence& m) {
        for (auto& n : m.names) n = "M" + n;
    });
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const auto r = solve(q(take) + " --skeleton paper15 -o " + q(dir / "out.bvh"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no marker is named after a joint"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.bvh"));
}

TEST(SolveErrors, AMarkerSetThatCannotDefineAJoint) {
    const fs::path dir = test::scratch_dir("solve_err_define");
    const fs::path take = paper15_take(dir);
    // The knee's frame spans one direction only (x and y from the same markers).
    std::string set = R"({"format": "huecap-markerset", "name": "broken", "skeleton": "paper15", "joints": {
        "pelvis": {"mean": ["pelvis"]}, "l_hip": {"mean": ["l_hip"]}, "r_hip": {"mean": ["r_hip"]},
        "l_knee": {"mean": ["l_knee"], "frame": {"x": ["l_hip", "l_ankle"], "y": ["l_hip", "l_ankle"]}, "offset": [0, 0, 0.05]}}})";
    write_file_atomically(dir / "broken.json", set);
    auto r = solve(q(take) + " --markerset " + q(dir / "broken.json") + " -o " + q(dir / "ok.bvh"));
    EXPECT_EQ(r.exit_code, 0) << r.output;  // the other joints still pose
    EXPECT_NE(r.output.find("cannot define l_knee (no frame gives it a position"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "ok.bvh"));
    // A joint the skeleton does not have.
    write_file_atomically(dir / "elsewhere.json", R"({"format": "huecap-markerset", "name": "elsewhere",
        "skeleton": "paper15", "joints": {"pelvis": {"mean": ["pelvis"]}, "tail": {"mean": ["l_hip"]}}})");
    r = solve(q(take) + " --markerset " + q(dir / "elsewhere.json") + " -o " + q(dir / "out.bvh"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("defines joint 'tail', which the skeleton does not have"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.bvh"));
}

TEST(SolveErrors, NoUsableFrames) {
    const fs::path dir = test::scratch_dir("solve_err_frames");
    const fs::path take = paper15_take(dir, [](MarkerSequence& m) {
        for (auto& p : m.positions) p = missing_position();
    });
    const auto r = solve(q(take) + " --markerset paper15 -o " + q(dir / "out.glb"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no usable frames"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(SolveErrors, UnknownOutputTypeIsRefusedBeforeSolving) {
    const fs::path dir = test::scratch_dir("solve_err_output");
    const fs::path take = paper15_take(dir);
    const auto r = solve(q(take) + " -o " + q(dir / "out.fbx"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find(".bvh, .glb or .gltf"), std::string::npos) << r.output;
}

TEST(SolveErrors, Paper15TakeSolvesThroughTheCli) {
    const fs::path dir = test::scratch_dir("solve_ok_paper15");
    const fs::path take = paper15_take(dir);
    const auto r = solve(q(take) + " -o " + q(dir / "out.bvh") + " --report " + q(dir / "r.json"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("marker set: paper15 (detected"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "out.bvh"));
}
