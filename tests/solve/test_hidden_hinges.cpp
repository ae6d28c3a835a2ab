// Hidden limbs: a family of noisy synthetic takes in which a knee marker, and separately a
// wrist marker, vanish for runs of 0.5 s inside the take (bridged across the gap). The limb's
// bend from continuity and the triangle (solve/hidden_hinges.hpp) must follow the truth more
// closely in those frames than the solve from the bridged targets does, over the family (the
// smooth sinusoids of these takes suit a bridged position well; a walk's knee does not).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// RMS (degrees) of a hinge's angle against the truth's over `frames`.
double bend_rms_deg(const Clip& truth, const Clip& solved, int joint, const Eigen::Vector3d& axis,
                    const std::vector<int>& frames) {
    double sq = 0;
    for (int f : frames) sq += std::pow(hinge_angle(solved.rotation(f, joint), axis) - hinge_angle(truth.rotation(f, joint), axis), 2);
    return frames.empty() ? 0.0 : std::sqrt(sq / frames.size()) * 180 / M_PI;
}

}  // namespace

TEST(HiddenHinges, HiddenKneeAndWristFollowTheTruth) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const int knee = t.skeleton.find("l_knee"), elbow = t.skeleton.find("r_elbow");
    double sq[4] = {0, 0, 0, 0};  // squared RMS summed over seeds: knee on, off; elbow on, off
    for (unsigned seed : {1u, 2u, 3u}) {
        test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 180, 30.0, seed, 0.005, 10 + seed);
        std::vector<int> knee_hidden, wrist_hidden;
        const float nan = std::numeric_limits<float>::quiet_NaN();
        const int run = 15;  // 0.5 s at 30 frames/s: the longest gap the solve bridges by default
        for (int first : {20, 70, 130})
            for (int f = first; f < first + run; ++f) {
                take.markers.at(f, take.markers.find("l_knee")) = Eigen::Vector3f::Constant(nan);
                knee_hidden.push_back(f);
            }
        for (int f = 100; f < 112; ++f) {
            take.markers.at(f, take.markers.find("r_wrist")) = Eigen::Vector3f::Constant(nan);
            wrist_hidden.push_back(f);
        }
        auto solve = [&](bool hidden_hinges) {
            SolveOptions o = test::random_motion_options();
            o.hidden_hinges.enabled = hidden_hinges;
            return solve_markers(take.markers, take.set, t, o);
        };
        const SolveResult on = solve(true), off = solve(false);
        const double knee_on = bend_rms_deg(take.truth, on.clip, knee, t.hinges[knee]->axis, knee_hidden);
        const double knee_off = bend_rms_deg(take.truth, off.clip, knee, t.hinges[knee]->axis, knee_hidden);
        const double elbow_on = bend_rms_deg(take.truth, on.clip, elbow, t.hinges[elbow]->axis, wrist_hidden);
        const double elbow_off = bend_rms_deg(take.truth, off.clip, elbow, t.hinges[elbow]->axis, wrist_hidden);
        std::printf("seed %u: hidden knee bend RMS %.2f deg (bridged targets: %.2f); elbow above a hidden wrist %.2f "
                    "(%.2f); %d limb targets placed\n",
                    seed, knee_on, knee_off, elbow_on, elbow_off, on.report.hidden_limb_samples);
        EXPECT_GE(on.report.hidden_limb_samples, static_cast<int>(knee_hidden.size() + wrist_hidden.size()));
        EXPECT_EQ(off.report.hidden_limb_samples, 0);
        // Seed by seed, never much worse than the bridged targets...
        EXPECT_LT(knee_on, 1.5 * knee_off + 1.0);
        EXPECT_LT(elbow_on, 1.5 * elbow_off + 1.0);
        sq[0] += knee_on * knee_on, sq[1] += knee_off * knee_off, sq[2] += elbow_on * elbow_on, sq[3] += elbow_off * elbow_off;
    }
    // ... and over the family clearly better.
    EXPECT_LT(std::sqrt(sq[0]), 0.8 * std::sqrt(sq[1])) << "hidden knee";
    EXPECT_LT(std::sqrt(sq[2]), 0.8 * std::sqrt(sq[3])) << "elbow above a hidden wrist";
}
