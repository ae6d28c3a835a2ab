// The label report of a capture (per marker: labelled, unlabelled, repaired) and the
// unlabelled trajectories a capture keeps, which the solver ignores.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "huecap/atomic_file.hpp"
#include "huecap/capture/label_report.hpp"
#include "huecap/error.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/track/unlabelled_points.hpp"
#include "support/test_support.hpp"
#include "../track/synthetic_walk.hpp"

using namespace huecap;
using namespace huecap::test;

namespace {

FramePoint at(double x, double y, double z) {
    FramePoint p;
    p.position = {x, y, z};
    p.confidence = 0.8;
    return p;
}

}  // namespace

TEST(LabelReport, PerMarkerFiguresAndTheTakesUnlabelledPoints) {
    CaptureResult r;
    r.stats.frames = 10;
    r.stats.points = 150;
    r.stats.labelled = 140;
    r.stats.unlabelled = 7;
    r.markers.names = {"pelvis", "l_wrist", "*1", "*2"};
    r.markers.resize(10);
    r.report.push_back({"pelvis", 10, 0, 0, 0, 0});
    r.report.push_back({"l_wrist", 7, 3, 1, 3, 2});
    const nlohmann::json j = nlohmann::json::parse(label_report_json(r, 30.0));
    EXPECT_EQ(j["format"], "huecap-label-report");
    EXPECT_EQ(j["frames"], 10);
    EXPECT_EQ(j["unlabelled_points"], 7);
    EXPECT_EQ(j["unlabelled_trajectories"], 2);
    ASSERT_EQ(j["markers"].size(), 2u);
    EXPECT_EQ(j["markers"][1]["name"], "l_wrist");
    EXPECT_EQ(j["markers"][1]["labelled"], 7);
    EXPECT_EQ(j["markers"][1]["unlabelled"], 3);
    EXPECT_EQ(j["markers"][1]["longest_gap"], 3);
    EXPECT_EQ(j["markers"][1]["swaps_repaired"], 2);

    const auto dir = huecap::test::scratch_dir("label_report");
    write_label_report(r, 30.0, dir / "report.json");
    EXPECT_EQ(nlohmann::json::parse(read_file(dir / "report.json")), j);
    EXPECT_THROW(write_label_report(r, 30.0, dir / "no_such_folder" / "report.json"), Error);
}

// The solve of a take with unlabelled trajectories equals the solve without them.
TEST(UnlabelledPoints, SolveIgnoresThem) {
    WalkSettings s;
    const auto truth = synthetic_walk(40, s);
    MarkerSequence labelled;
    for (const WalkMarker& m : walk_markers()) labelled.names.push_back(m.name);
    labelled.rate = s.rate;
    labelled.resize(40);
    UnlabelledPoints u;
    for (int f = 0; f < 40; ++f) {
        for (int m = 0; m < 16; ++m) labelled.at(f, m) = truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)].cast<float>();
        // Stray points: a hand-held prop and a reflection, near the body.
        u.add_frame({at(0.3, 1.0 + 0.01 * f, -6.5), at(-0.5, 0.2, -7.2)});
    }
    MarkerSequence with = labelled;
    u.append_to(with);
    ASSERT_EQ(with.marker_count(), 18);
    const MarkerSet set = find_marker_set("paper15");
    const SkeletonTemplate skeleton = find_skeleton_template("paper15");
    const SolveResult a = solve_markers(labelled, set, skeleton);
    const SolveResult b = solve_markers(with, set, skeleton);
    ASSERT_EQ(a.clip.frame_count(), b.clip.frame_count());
    for (int f = 0; f < a.clip.frame_count(); ++f)
        EXPECT_NEAR((a.clip.translation(f, 0) - b.clip.translation(f, 0)).norm(), 0.0, 1e-9) << "frame " << f;
}
