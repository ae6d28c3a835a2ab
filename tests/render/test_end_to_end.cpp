// The whole chain on the built-in walk, in memory: synth -> detect -> link, triangulate, track
// -> solve, judged against the ground truth: labels right wherever both cameras see a marker,
// 3-D marker error within 1.5x the eq. 11 depth resolution, knee flexion close to the truth.
#include <gtest/gtest.h>

#include <iostream>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/synth/synth.hpp"
#include "synth_capture.hpp"

namespace {

using namespace huecap;

// Runs the chain once for all tests of this file: 2 s of the walk at 30 frames/s.
const test::SynthChain& outcome() {
    static const test::SynthChain result = [] {
        synth::SynthOptions options;
        options.max_seconds = 2.0;
        options.rate = 30.0;
        options.noise_sigma = 1.5;
        test::SynthChain out = test::run_synth_chain(synth::plan_synth(builtin_walk(), options), options);
        std::cout << "end to end: " << out.found << "/" << out.visible << " visible samples found, "
                  << out.markers.mislabelled << " mislabelled of " << out.markers.samples << "; marker RMS "
                  << out.markers.rms_mm << " mm (max " << out.markers.max_mm << ", depth resolution "
                  << out.depth_resolution_mm << " mm at " << out.depth_m << " m); joint RMS " << out.motion.joint_rms_mm
                  << " mm; knee RMS " << out.motion.knee_rms_deg << " deg, elbow RMS " << out.motion.elbow_rms_deg
                  << " deg\n";
        return out;
    }();
    return result;
}

TEST(EndToEnd, LabelsAreRightAndMarkersWithinTheDepthResolution) {
    const test::SynthChain& o = outcome();
    EXPECT_GT(o.markers.samples, 500);
    EXPECT_EQ(o.markers.mislabelled, 0);
    EXPECT_LE(o.markers.rms_mm, 1.5 * o.depth_resolution_mm);
}

// Partly hidden markers (a leg passing in front of the other) are placed by the circle through
// their visible outline; with the centroid alone the knee flexion RMS was 13 deg here.
TEST(EndToEnd, EveryVisibleMarkerIsFoundAndKneesFollowTheTruth) {
    const test::SynthChain& o = outcome();
    EXPECT_GT(o.visible, 500);
    EXPECT_EQ(o.found, o.visible);
    EXPECT_LT(o.motion.knee_rms_deg, 5.0);
    EXPECT_LT(o.motion.elbow_rms_deg, 5.0);
}

}  // namespace
