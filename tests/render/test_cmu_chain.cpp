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
#include "huecap/synth/accuracy.hpp"
#include "huecap/synth/synth.hpp"
#include "huecap/solve/solve.hpp"
#include "support/test_support.hpp"
#include "synth_capture.hpp"

namespace {

using namespace huecap;

struct Outcome {
    synth::SynthPlan plan;
    test::SynthChain chain;
    // The same comparison for a solve that never bends (paper15 in its rest pose): how much knee
    // and elbow flexion the take has to get right.
    synth::MotionAccuracy unbent;
};

// Runs the chain once for all tests of this file: the first 4 s of the take at 30 frames/s.
const Outcome& outcome(const std::filesystem::path& bvh) {
    static const Outcome result = [&] {
        Outcome o;
        synth::SynthOptions options;
        options.max_seconds = 4.0;
        options.noise_sigma = 1.5;
        o.plan = synth::plan_synth(read_motion(bvh), options);
        const synth::SynthPlan& plan = o.plan;
        o.chain = test::run_synth_chain(plan, options);
        Clip rest;
        rest.skeleton = paper15_skeleton();
        rest.resize(plan.truth.frame_count());
        o.unbent = synth::compare_with_synth_truth(rest, plan);
        const test::SynthChain& out = o.chain;

        std::cout << "cmu_131_01 chain: " << plan.truth.frame_count() << " frames; " << out.found << "/" << out.visible
                  << " visible samples found, " << out.markers.mislabelled << " mislabelled of " << out.markers.samples
                  << "; marker RMS " << out.markers.rms_mm << " mm (depth resolution " << out.depth_resolution_mm
                  << " mm at " << out.depth_m << " m); joint RMS " << out.motion.joint_rms_mm << " mm; knee RMS "
                  << out.motion.knee_rms_deg << " deg (unbent " << o.unbent.knee_rms_deg << "), elbow RMS "
                  << out.motion.elbow_rms_deg << " deg (unbent " << o.unbent.elbow_rms_deg << ")\n";
        for (std::size_t j = 0; j < out.motion.joint_names.size(); ++j)
            std::cout << "  " << out.motion.joint_names[j] << " " << out.motion.rms_mm_per_joint[j] << " mm\n";
        return o;
    }();
    return result;
}

// synth put every paper15 marker on the CMU joint playing its role, by the CMU names.
TEST(CmuChain, MarkersSitOnTheCmuJointsOfTheirRoles) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const synth::SynthPlan& plan = outcome(bvh).plan;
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
    const test::SynthChain& o = outcome(bvh).chain;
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
    const synth::MotionAccuracy& motion = o.chain.motion;
    EXPECT_EQ(motion.joint_names.size(), 16u);
    EXPECT_EQ(motion.frames, 121);
    EXPECT_LT(motion.joint_rms_mm, 50.0);
    for (std::size_t j = 0; j < motion.joint_names.size(); ++j)
        EXPECT_LT(motion.rms_mm_per_joint[j], 100.0) << motion.joint_names[j];
    EXPECT_LT(motion.knee_rms_deg, 0.2 * o.unbent.knee_rms_deg);
    EXPECT_LT(motion.elbow_rms_deg, 0.2 * o.unbent.elbow_rms_deg);
}

}  // namespace
