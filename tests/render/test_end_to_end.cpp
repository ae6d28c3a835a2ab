// The whole chain on the built-in walk, in memory: synth -> detect -> link, triangulate, track
// -> solve, judged against the ground truth: labels right wherever both cameras see a marker,
// 3-D marker error within 1.5x the eq. 11 depth resolution, knee flexion close to the truth.
#include <gtest/gtest.h>

#include <iostream>

#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/detect/marker_detector.hpp"
#include "huecap/io/builtin_motions.hpp"
#include "huecap/render/accuracy.hpp"
#include "huecap/render/synth.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/track/capture_session.hpp"

namespace {

using namespace huecap;

struct Outcome {
    long visible = 0, found = 0;  // wholly visible truth samples, and those captured
    render::MarkerAccuracy markers;
    render::MotionAccuracy motion;
    double depth_resolution_mm = 0.0;
};

// Runs the chain once for all tests of this file.
const Outcome& outcome() {
    static const Outcome result = [] {
    Outcome out;
    render::SynthOptions options;
    options.max_seconds = 2.0;
    options.rate = 30.0;
    options.noise_sigma = 1.5;
    const render::SynthPlan plan = render::plan_synth(builtin_walk(), options);
    render::SynthRenderer synth(plan, options);

    const MarkerSet set = find_marker_set("paper15");
    const MarkerColourSet colours = default_marker_colours();
    const auto rest = world_positions(builtin_squat({30.0, 0.1}), 0);  // standing, arms down
    const Skeleton skeleton = paper15_skeleton();
    TrackerModel model;
    std::vector<std::string> optional;
    for (const auto& d : set.markers) {
        model.markers.push_back({d.name, colours.index_of(d.colour), rest[skeleton.find(d.name)]});
        if (d.optional) optional.push_back(d.name);
    }
    CaptureOptions capture_options;
    capture_options.tracker.rate = plan.truth.rate;
    CaptureSession session(plan.rig, model, capture_options);
    MarkerDetector detector(colours);
    std::vector<std::vector<render::MarkerVisibility>> left_seen, right_seen;
    std::vector<Blob> lb, rb;
    for (int i = 0; i < synth.frame_count(); ++i) {
        std::vector<render::MarkerVisibility> lv, rv;
        const render::SynthFrame frame = synth.render(i, &lv, &rv);
        detector.detect(frame.left, lb);
        detector.detect(frame.right, rb);
        session.add_frame(lb, rb);
        left_seen.push_back(lv);
        right_seen.push_back(rv);
    }
    const MarkerSequence captured = session.result(optional);
    long& visible = out.visible;
    long& found = out.found;

    // Labels: where both cameras see a ball whole, the marker is found under its own name.
    for (int f = 0; f < plan.truth.frame_count(); ++f)
        for (int m = 0; m < plan.truth.marker_count(); ++m) {
            if (left_seen[f][m].fraction() < 0.95 || right_seen[f][m].fraction() < 0.95) continue;
            ++visible;
            const int c = captured.find(plan.truth.names[m]);
            if (c >= 0 && !captured.is_missing(f, c)) ++found;
        }
    const render::MarkerAccuracy ma = render::compare_markers(captured, plan.truth);
    double depth = 0;
    for (int f = 0; f < plan.truth.frame_count(); ++f)
        for (int m = 0; m < plan.truth.marker_count(); ++m)
            depth += plan.rig.world_to_rig(plan.truth.at(f, m).cast<double>()).z();
    depth /= plan.truth.frame_count() * plan.truth.marker_count();
    const double dz_mm = 1000 * render::depth_resolution_m(plan.rig.disparity_constant(), depth);

    const SolveResult solved = solve_markers(captured, set, find_skeleton_template("paper15"));
    const render::MotionAccuracy mo = render::compare_motions(solved.clip, render::truth_clip(plan), plan.truth.names);
    std::cout << "end to end: " << found << "/" << visible << " visible samples found, " << ma.mislabelled
              << " mislabelled of " << ma.samples << "; marker RMS " << ma.rms_mm << " mm (max " << ma.max_mm
              << ", depth resolution " << dz_mm << " mm at " << depth << " m); joint RMS " << mo.joint_rms_mm
              << " mm; knee RMS " << mo.knee_rms_deg << " deg, elbow RMS " << mo.elbow_rms_deg << " deg\n";
    out.markers = ma;
    out.motion = mo;
    out.depth_resolution_mm = dz_mm;
    return out;
    }();
    return result;
}

TEST(EndToEnd, LabelsAreRightAndMarkersWithinTheDepthResolution) {
    const Outcome& o = outcome();
    EXPECT_GT(o.markers.samples, 500);
    EXPECT_EQ(o.markers.mislabelled, 0);
    EXPECT_LE(o.markers.rms_mm, 1.5 * o.depth_resolution_mm);
}

// Partly hidden markers (a leg passing in front of the other) are placed by the circle through
// their visible outline; with the centroid alone the knee flexion RMS was 13 deg here.
TEST(EndToEnd, EveryVisibleMarkerIsFoundAndKneesFollowTheTruth) {
    const Outcome& o = outcome();
    EXPECT_GT(o.visible, 500);
    EXPECT_EQ(o.found, o.visible);
    EXPECT_LT(o.motion.knee_rms_deg, 5.0);
    EXPECT_LT(o.motion.elbow_rms_deg, 5.0);
}

}  // namespace
