// The temporal solve where targets vanish at the end of a take: a joint whose targets are gone
// has no information there, and the smoothness prior alone would carry its last motion on as a
// polynomial (a hinge bending on past its truth by tens of degrees). The information floor keeps
// it where the per-frame solve holds it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// Largest change of a hinge's angle (degrees) over the frames from `first` to the end.
double drift_deg(const Clip& clip, int joint, const Eigen::Vector3d& axis, int first) {
    auto angle = [&](int f) {
        const Eigen::Quaterniond q = clip.rotation(f, joint);
        return 2.0 * std::atan2((q.w() < 0 ? -1.0 : 1.0) * q.vec().dot(axis), std::abs(q.w())) * 180 / M_PI;
    };
    double worst = 0;
    for (int f = first; f < clip.frame_count(); ++f) worst = std::max(worst, std::abs(angle(f) - angle(first)));
    return worst;
}

}  // namespace

TEST(TemporalEnds, VanishedTargetsAreHeldNotExtrapolated) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const int elbow = t.skeleton.find("l_elbow"), knee = t.skeleton.find("r_knee");
    for (unsigned seed : {1u, 2u, 3u}) {
        test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 180, 60.0, seed, 0.005, seed);
        MarkerSequence& markers = take.markers;
        const int gone = 150;  // the wrist and the foot vanish for the last 30 frames
        for (int f = gone; f < markers.frame_count(); ++f)
            for (const char* name : {"l_wrist", "r_ankle", "r_toe"})
                markers.at(f, markers.find(name)) = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
        // The floor alone (hidden_hinges off: it would hold the vanished limbs' bends itself).
        auto solve = [&](double floor, bool hidden_hinges) {
            SolveOptions o = test::random_motion_options();
            o.temporal.information_floor = floor;
            o.hidden_hinges.enabled = hidden_hinges;
            return solve_markers(markers, take.set, t, o).clip;
        };
        const Clip held = solve(TemporalOptions{}.information_floor, false), free = solve(0.0, false);
        const Clip defaults = solve(TemporalOptions{}.information_floor, true);
        EXPECT_LT(drift_deg(defaults, elbow, t.hinges[elbow]->axis, gone - 1), 6.0);
        EXPECT_LT(drift_deg(defaults, knee, t.hinges[knee]->axis, gone - 1), 6.0);
        const double held_elbow = drift_deg(held, elbow, t.hinges[elbow]->axis, gone - 1);
        const double held_knee = drift_deg(held, knee, t.hinges[knee]->axis, gone - 1);
        const double free_elbow = drift_deg(free, elbow, t.hinges[elbow]->axis, gone - 1);
        const double free_knee = drift_deg(free, knee, t.hinges[knee]->axis, gone - 1);
        std::printf("seed %u: after the targets vanish, elbow moves %.1f deg and knee %.1f deg (no floor: %.1f, %.1f)\n",
                    seed, held_elbow, held_knee, free_elbow, free_knee);
        EXPECT_LT(held_elbow, 6.0);
        EXPECT_LT(held_knee, 6.0);
        EXPECT_GT(std::max(free_elbow, free_knee), 2.5 * std::max(held_elbow, held_knee)) << "the floor must matter";
    }
}
