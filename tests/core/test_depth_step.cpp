// Eq. 11 in its one place (depth_step_m): the step between neighbouring disparities on a family of
// rigs, and the stereo covariance's spread along the ray built from the same step.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "huecap/depth_step.hpp"
#include "huecap/point_uncertainty.hpp"

using namespace huecap;

TEST(DepthStep, IsTheDepthChangeBetweenDisparities) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> K_of(20.0, 2000.0), D_of(1.0, 400.0), s_of(0.01, 3.0);
    for (int i = 0; i < 2000; ++i) {
        const double K = K_of(rng), D = D_of(rng), s = i % 2 ? 1.0 : s_of(rng);
        const double z = K / D;
        const double expected = z - K / (D + s);
        EXPECT_NEAR(depth_step_m(K, z, s), expected, 1e-12 * z) << "K " << K << " D " << D << " s " << s;
        if (s == 1.0) {
            EXPECT_EQ(depth_step_m(K, z), depth_step_m(K, z, 1.0));
        }
    }
    // The paper's rig, K = 256 px m: one pixel is 275 mm of depth at 30 px (Table 5).
    EXPECT_EQ(std::lround(1000 * depth_step_m(256.0, 256.0 / 30)), 275);
}

TEST(DepthStep, StereoCovarianceSpreadsAlongTheRayByTheStep) {
    StereoUncertainty u;
    u.focal_px = 1066.7;
    u.baseline_m = 0.24;
    u.pixel_sigma = 0.3;
    u.isotropic_sigma_m = 0.0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> xy(-2.0, 2.0), depth(1.0, 12.0);
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d x(xy(rng), xy(rng), depth(rng));  // rig frame = world here
        const Eigen::Vector3d ray = x.normalized();
        const double along = std::sqrt(ray.dot(u.covariance(x) * ray));
        const double expected = x.norm() / x.z() * depth_step_m(u.focal_px * u.baseline_m, x.z(), std::sqrt(2.0) * u.pixel_sigma);
        EXPECT_NEAR(along, expected, 1e-12) << "point " << x.transpose();
        // The finite step is the derivative's value to within the step's share of the disparity.
        const double derivative = x.norm() * x.z() * std::sqrt(2.0) * u.pixel_sigma / (u.focal_px * u.baseline_m);
        EXPECT_NEAR(along / derivative, 1.0, std::sqrt(2.0) * u.pixel_sigma * x.z() / (u.focal_px * u.baseline_m) + 1e-12);
    }
}
