// Segment shapes fitted to the subject: a family of subjects whose pelvis and chest differ from
// the paper15 template in their proportions (hips narrower or wider than the template's
// direction gives, shoulders higher or lower), solved from noisy joint markers. Bone lengths
// alone keep the template's proportions; the fitted shapes must find the subject's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "huecap/solve/segment_shapes.hpp"
#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// paper15 with the hips, spine and shoulders moved against each other by up to 5 cm per axis.
SkeletonTemplate distorted_subject(const SkeletonTemplate& t, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    SkeletonTemplate s = t;
    for (const char* name : {"l_hip", "r_hip", "chest", "neck", "l_shoulder", "r_shoulder"}) {
        const int j = s.skeleton.find(name);
        s.skeleton.joints[j].offset += 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    return s;
}

double distance(const Clip& clip, int frame, const char* a, const char* b) {
    const auto p = world_positions(clip, frame);
    return (p[clip.skeleton.find(a)] - p[clip.skeleton.find(b)]).norm();
}

}  // namespace

TEST(SegmentShapes, SubjectProportionsFoundFromNoisyMarkers) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
        const SkeletonTemplate subject = distorted_subject(t, seed);
        const test::ClosedLoopTake take = test::noisy_closed_loop(subject, t.skeleton, 240, 60.0, seed, 0.005, 50 + seed);
        const Clip& truth = take.truth;
        auto solve = [&](bool shapes) {
            SolveOptions o = test::random_motion_options();
            o.fit_segment_shapes = shapes;
            return solve_markers(take.markers, take.set, t, o).clip;
        };
        const Clip fitted = solve(true), lengths_only = solve(false);
        const double hips = distance(truth, 0, "l_hip", "r_hip"), shoulders = distance(truth, 0, "l_shoulder", "r_shoulder");
        const double rms_fitted = test::joint_rms_mm(truth, fitted), rms_lengths = test::joint_rms_mm(truth, lengths_only);
        std::printf("seed %u: hips %.3f m apart, solved %.3f (lengths only %.3f); shoulders %.3f, solved %.3f (%.3f); "
                    "joint RMS %.1f mm fitted, %.1f lengths only\n",
                    seed, hips, distance(fitted, 0, "l_hip", "r_hip"), distance(lengths_only, 0, "l_hip", "r_hip"),
                    shoulders, distance(fitted, 0, "l_shoulder", "r_shoulder"),
                    distance(lengths_only, 0, "l_shoulder", "r_shoulder"), rms_fitted, rms_lengths);
        EXPECT_NEAR(distance(fitted, 0, "l_hip", "r_hip"), hips, 0.004);
        EXPECT_NEAR(distance(fitted, 0, "l_shoulder", "r_shoulder"), shoulders, 0.004);
        EXPECT_NEAR(distance(fitted, 0, "l_hip", "chest"), distance(truth, 0, "l_hip", "chest"), 0.004);
        EXPECT_LT(rms_fitted, 0.6 * rms_lengths);
        EXPECT_LT(rms_fitted, 4.0);
    }
}

TEST(SegmentShapes, TemplateSubjectKeepsItsShape) {
    // Markers from the template itself: the fitted shapes are the template's, within the noise.
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 240, 60.0, 9, 0.005, 9);
    const JointTargets targets = compute_joint_targets(bind_marker_set(take.set, t.skeleton, take.markers.names),
                                                       take.markers, t.skeleton.joint_count());
    Skeleton fitted = t.skeleton;
    EXPECT_EQ(fit_segment_shapes(fitted, targets), 2);  // the pelvis and the chest
    for (int j = 0; j < fitted.joint_count(); ++j)
        EXPECT_LT((fitted.joints[j].offset - t.skeleton.joints[j].offset).norm(), 0.003) << fitted.joints[j].name;
}

TEST(SegmentShapes, TooFewFramesLeaveTheSkeletonAlone) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const Clip truth = test::synthetic_clip(distorted_subject(t, 5), 8, 60.0, 5);
    const MarkerSequence markers = test::joints_as_markers(truth);
    const MarkerSet set = marker_set_from_joint_names(t.skeleton, markers.names);
    const JointTargets targets = compute_joint_targets(bind_marker_set(set, t.skeleton, markers.names), markers,
                                                       t.skeleton.joint_count());
    Skeleton fitted = t.skeleton;
    EXPECT_EQ(fit_segment_shapes(fitted, targets), 0);
    for (int j = 0; j < fitted.joint_count(); ++j) EXPECT_EQ(fitted.joints[j].offset, t.skeleton.joints[j].offset);
}
