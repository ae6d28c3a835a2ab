// The whole chain on a real recorded motion, the CMU start-walk-stop take 131_01 (a 31-joint CMU
// skeleton in its own units), in memory: synth (paper15 markers on the CMU joints playing their
// roles) -> detect -> link, triangulate, track -> solve onto paper15, judged against the CMU
// joints under the markers. The bounds sit above what the chain measures today (see each one),
// so a regression in any stage breaks them; they are not the measured figures.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/io/read.hpp"
#include "huecap/render/accuracy.hpp"
#include "huecap/render/synth.hpp"
#include "huecap/solve/solve.hpp"
#include "support/test_support.hpp"
#include "synth_capture.hpp"

namespace {

using namespace huecap;

struct Outcome {
    render::SynthPlan plan;
    long visible = 0, found = 0;  // truth samples wholly seen by both cameras, and those captured
    render::MarkerAccuracy markers;
    render::MotionAccuracy motion;
    // The same comparison for a solve that never bends (paper15 in its rest pose): how much knee
    // and elbow flexion the take has to get right.
    render::MotionAccuracy unbent;
    double depth_resolution_mm = 0.0;
};

// Runs the chain once for all tests of this file: the first 4 s of the take at 30 frames/s.
const Outcome& outcome(const std::filesystem::path& bvh) {
    static const Outcome result = [&] {
        Outcome out;
        render::SynthOptions options;
        options.max_seconds = 4.0;
        options.noise_sigma = 1.5;
        out.plan = render::plan_synth(read_motion(bvh), options);
        const render::SynthPlan& plan = out.plan;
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
        Clip rest;
        rest.skeleton = paper15_skeleton();
        rest.resize(plan.truth.frame_count());
        out.unbent = render::compare_with_synth_truth(rest, plan);

        std::cout << "cmu_131_01 chain: " << plan.truth.frame_count() << " frames; " << out.found << "/" << out.visible
                  << " visible samples found, " << out.markers.mislabelled << " mislabelled of " << out.markers.samples
                  << "; marker RMS " << out.markers.rms_mm << " mm (depth resolution " << out.depth_resolution_mm
                  << " mm at " << depth << " m); joint RMS " << out.motion.joint_rms_mm << " mm; knee RMS "
                  << out.motion.knee_rms_deg << " deg (unbent " << out.unbent.knee_rms_deg << "), elbow RMS "
                  << out.motion.elbow_rms_deg << " deg (unbent " << out.unbent.elbow_rms_deg << ")\n";
        for (std::size_t j = 0; j < out.motion.joint_names.size(); ++j)
            std::cout << "  " << out.motion.joint_names[j] << " " << out.motion.rms_mm_per_joint[j] << " mm\n";
        return out;
    }();
    return result;
}

// synth put every paper15 marker on the CMU joint playing its role, by the CMU names.
TEST(CmuChain, MarkersSitOnTheCmuJointsOfTheirRoles) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const render::SynthPlan& plan = outcome(bvh).plan;
    const auto joint_of = [&](const std::string& marker) {
        for (std::size_t m = 0; m < plan.truth.names.size(); ++m)
            if (plan.truth.names[m] == marker)
                return plan.motion.skeleton.joints[static_cast<std::size_t>(plan.marker_joint[m])].name;
        return std::string("(none)");
    };
    EXPECT_EQ(joint_of("pelvis"), "Hips");
    EXPECT_EQ(joint_of("l_hip"), "LeftHip");
    EXPECT_EQ(joint_of("l_knee"), "LeftKnee");
    EXPECT_EQ(joint_of("r_ankle"), "RightAnkle");
    EXPECT_EQ(joint_of("head"), "Head");
    // The take as recorded, 120 frames/s, picked down to 30.
    EXPECT_EQ(plan.truth.frame_count(), 121);
    EXPECT_DOUBLE_EQ(plan.truth.rate, 30.0);
}

// Measured: 995 of 997 wholly visible samples found, 1 of 1807 mislabelled, marker RMS 14 mm,
// 0.10 of the depth resolution (eq. 11) at the actor's 5.9 m (frames are handed over losslessly
// here; the demo's MP4 round trip costs more).
TEST(CmuChain, MarkersAreFoundAndWithinTheDepthResolution) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Outcome& o = outcome(bvh);
    EXPECT_GT(o.visible, 800);
    EXPECT_GE(o.found, o.visible * 97 / 100);
    EXPECT_LE(o.markers.mislabelled, o.markers.samples / 100);
    EXPECT_LE(o.markers.rms_mm, 0.15 * o.depth_resolution_mm);
}

// Measured: joint RMS 37 mm (the worst joint, the left hip, 71 mm: paper15's rigid pelvis
// against CMU's hip joints), knee flexion RMS 7.0 deg of the 67 deg an unbent solve would miss by,
// elbow 8.8 of 80.
TEST(CmuChain, SolvedPaper15FollowsTheCmuJoints) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const Outcome& o = outcome(bvh);
    EXPECT_EQ(o.motion.joint_names.size(), 16u);
    EXPECT_EQ(o.motion.frames, 121);
    EXPECT_LT(o.motion.joint_rms_mm, 50.0);
    for (std::size_t j = 0; j < o.motion.joint_names.size(); ++j)
        EXPECT_LT(o.motion.rms_mm_per_joint[j], 100.0) << o.motion.joint_names[j];
    EXPECT_LT(o.motion.knee_rms_deg, 0.2 * o.unbent.knee_rms_deg);
    EXPECT_LT(o.motion.elbow_rms_deg, 0.2 * o.unbent.elbow_rms_deg);
}

}  // namespace
