// The whole chain on the built-in walk, in memory: synth -> detect -> link, triangulate, track
// -> solve, judged against the ground truth: labels right wherever both cameras see a marker,
// 3-D marker error within 1.5x the eq. 11 depth resolution, knee flexion close to the truth.
#include <gtest/gtest.h>

#include <iostream>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/render/accuracy.hpp"
#include "huecap/render/synth.hpp"
#include "huecap/solve/solve.hpp"
#include "synth_capture.hpp"

namespace {

using namespace huecap;

struct Outcome {
    long visible = 0, found = 0;  // truth samples wholly seen by both cameras, and those captured
    render::MarkerAccuracy markers;
    render::MotionAccuracy motion;
    double depth_resolution_mm = 0.0;
};

// Runs the chain once for all tests of this file: 2 s of the walk at 30 frames/s.
const Outcome& outcome() {
    static const Outcome result = [] {
        Outcome out;
        render::SynthOptions options;
        options.max_seconds = 2.0;
        options.rate = 30.0;
        options.noise_sigma = 1.5;
        const render::SynthPlan plan = render::plan_synth(builtin_walk(), options);
        const MarkerSet set = find_marker_set("paper15");
        const test::SynthCapture capture = test::capture_synth_take(plan, options, set);
        const MarkerSequence& captured = capture.captured;
        const test::SynthCapture::Visible seen = capture.count_visible(plan.truth, 0.95);
        out.visible = seen.visible;
        out.found = seen.found;
        const double depth = render::mean_marker_depth_m(plan);
        out.depth_resolution_mm = 1000 * render::depth_resolution_m(plan.rig.disparity_constant(), depth);
        out.markers = render::compare_markers(captured, plan.truth);
        const SolveResult solved = solve_markers(captured, set, find_skeleton_template("paper15"));
        out.motion = render::compare_with_synth_truth(solved.clip, plan);
        std::cout << "end to end: " << out.found << "/" << out.visible << " visible samples found, "
                  << out.markers.mislabelled << " mislabelled of " << out.markers.samples << "; marker RMS "
                  << out.markers.rms_mm << " mm (max " << out.markers.max_mm << ", depth resolution "
                  << out.depth_resolution_mm << " mm at " << depth << " m); joint RMS " << out.motion.joint_rms_mm
                  << " mm; knee RMS " << out.motion.knee_rms_deg << " deg, elbow RMS " << out.motion.elbow_rms_deg
                  << " deg\n";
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
