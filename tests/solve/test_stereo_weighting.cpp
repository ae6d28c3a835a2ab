// Covariance weighting and the temporal prior, each switched off in turn on stereo-like noise: a
// family of synthetic takes of the paper15 template filmed by a virtual paper rig from 4 m, every
// marker moved by a draw from its own covariance (about 30 times larger along its depth than
// across). Each of the two must lower the joint error on its own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "huecap/solve/solve.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// The paper's rig (f 1066.7 px, b 240 mm) 4 m in front of where the take starts, looking at it.
StereoUncertainty rig_at_four_metres(const Clip& clip) {
    StereoUncertainty u;
    u.focal_px = 8.0 * 640 / 4.8;
    u.baseline_m = 0.24;
    u.pixel_sigma = 0.3;
    u.isotropic_sigma_m = 0.0;  // stereo noise alone
    const Eigen::Vector3d target = world_positions(clip, 0)[0];
    u.rig_origin = target + Eigen::Vector3d(4.0, 0.0, 0.0);
    // Rig x right, y down, z forward (towards -X of the world), so the walk (+Z) crosses the view.
    Eigen::Matrix3d r;
    r.col(0) = Eigen::Vector3d(0, 0, 1);    // rig x -> world +Z
    r.col(1) = Eigen::Vector3d(0, -1, 0);   // rig y (down) -> world -Y
    r.col(2) = Eigen::Vector3d(-1, 0, 0);   // rig z (forward) -> world -X
    u.rig_to_world = r;
    return u;
}

// Every sample moved by a draw from its own covariance.
void add_stereo_noise(MarkerSequence& m, const StereoUncertainty& u, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    for (auto& p : m.positions) {
        const Eigen::LLT<Eigen::Matrix3d> llt(u.covariance(p.cast<double>()));
        p += (llt.matrixL() * Eigen::Vector3d(g(rng), g(rng), g(rng))).cast<float>();
    }
}

}  // namespace

TEST(StereoWeighting, CovarianceAndTemporalPriorEachMatter) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    for (unsigned seed : {1u, 2u, 3u}) {
        test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 240, 60.0, seed, 0.0, 0);
        const Clip& truth = take.truth;
        const StereoUncertainty rig = rig_at_four_metres(truth);
        add_stereo_noise(take.markers, rig, 100 + seed);
        auto solve = [&](bool weighted, bool temporal) {
            SolveOptions o = test::random_motion_options();
            o.calibrate = false;  // the template's own lengths: the comparison is about the weights
            o.temporal.enabled = temporal;
            if (weighted) o.stereo = rig;
            return test::joint_rms_mm(truth, solve_markers(take.markers, take.set, t, o).clip);
        };
        const double both = solve(true, true), no_weights = solve(false, true), no_prior = solve(true, false),
                     neither = solve(false, false);
        std::printf("seed %u: joint RMS %.1f mm with both, %.1f without covariance weighting, %.1f without the "
                    "temporal prior, %.1f with neither\n", seed, both, no_weights, no_prior, neither);
        EXPECT_LT(both, 0.8 * no_weights) << "covariance weighting";
        EXPECT_LT(both, 0.8 * no_prior) << "temporal prior";
        EXPECT_LT(no_prior, neither) << "covariance weighting, per frame";
    }
}
