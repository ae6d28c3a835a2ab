// Triangulation (eq. 6, 7), the paper's Table 5 and the eq. 10-11 depth resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "huecap/error.hpp"
#include "huecap/stereo/triangulate.hpp"

using namespace huecap;

TEST(DepthTable, ReproducesThePapersTableFive) {
    // Table 5 as printed (mm), for D = 30..34 and 57..60 px.
    const std::pair<int, int> printed[] = {{30, 8533}, {31, 8258}, {32, 8000}, {33, 7758}, {34, 7529},
                                           {57, 4491}, {58, 4414}, {59, 4339}, {60, 4267}};
    const auto rows = depth_table(StereoRig::paper(), 30, 60);
    ASSERT_EQ(rows.size(), 31u);
    for (const auto& [d, z_mm] : printed) {
        const DepthTableRow& row = rows[static_cast<std::size_t>(d - 30)];
        EXPECT_EQ(row.disparity_px, d);
        // The paper rounds to the nearest mm: 7757.6 -> 7758, 4413.8 -> 4414 (floor would not).
        EXPECT_EQ(std::lround(row.depth_m * 1000.0), z_mm) << "D = " << d;
    }
}

TEST(DepthTable, EquationElevenIsTheOnePixelStep) {
    const StereoRig rig = StereoRig::paper();
    const double K_mm = 640 / 4.8 * 240 * 8;  // (N/alpha) b f in px mm
    EXPECT_DOUBLE_EQ(K_mm, 256000.0);
    for (int d : {1, 10, 30, 45, 60, 200}) {
        const double z = K_mm / d, z_next = K_mm / (d + 1);
        EXPECT_NEAR(depth_resolution(rig, z / 1000) * 1000, z - z_next, 1e-9);
        EXPECT_NEAR(depth_resolution(rig, z / 1000) * 1000, z * z / (K_mm + z), 1e-9);
    }
    const auto rows = depth_table(rig, 30, 60);
    // "One pixel of disparity is 275 mm of depth at 30 px but 72 mm at 60 px."
    EXPECT_EQ(std::lround(rows.front().step_to_next_m * 1000), 275);
    EXPECT_EQ(std::lround(rows.back().step_from_previous_m * 1000), 72);
    // Eq. 10: whole-pixel disparity by floor; the measurable range ends where it reaches 0.
    EXPECT_EQ(pixel_disparity(rig, 8.0), 32);
    EXPECT_EQ(pixel_disparity(rig, 8.4), 30);  // 30.47 -> 30
    EXPECT_EQ(pixel_disparity(rig, 300.0), 0);
    EXPECT_THROW(depth_table(rig, 0, 10), Error);
}

TEST(Triangulate, InvertsProjectionForTheParallelRig) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0.2, 1.3, 7.0}, {0, 1.0, 0});
    const Eigen::Vector3d w(0.35, 1.62, -0.4);
    const StereoProjection p = project(rig, w);
    const StereoPoint s = triangulate(rig, p.left, p.right);
    EXPECT_LT((s.world - w).norm(), 1e-9);
    EXPECT_NEAR(s.disparity_px, p.left.x() - p.right.x(), 1e-12);
    EXPECT_NEAR(s.row_mismatch_px, 0.0, 1e-12);
    EXPECT_NEAR(s.depth_resolution_m, depth_resolution(rig, s.rig.z()), 1e-15);
    // Wrong-sign or zero disparity: at or beyond infinity.
    EXPECT_THROW(triangulate(rig, p.right, p.left), Error);
    EXPECT_THROW(triangulate(rig, p.left, p.left), Error);
}

TEST(Triangulate, SubPixelNoiseStaysWithinTheDepthResolution) {
    // Points at 3.5..8.5 m, each image coordinate off by up to a quarter pixel: the disparity is
    // off by at most half a pixel, so every depth error must lie within eq. 11's one-pixel step.
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0.0, 1.2, 6.0}, {0, 1.0, 0});
    std::mt19937 rng(20021);
    std::uniform_real_distribution<double> noise(-0.25, 0.25), lateral(-0.8, 0.8), depth(3.5, 8.5);
    double worst_ratio = 0.0, sum_sq = 0.0;
    int n = 0;
    for (int k = 0; k < 2000; ++k) {
        const Eigen::Vector3d rig_point(lateral(rng), lateral(rng), depth(rng));
        const Eigen::Vector3d w = rig.rig_to_world(rig_point);
        const StereoProjection p = project(rig, w);
        if (!p.visible()) continue;
        const Eigen::Vector2d l = p.left + Eigen::Vector2d(noise(rng), noise(rng));
        const Eigen::Vector2d r = p.right + Eigen::Vector2d(noise(rng), noise(rng));
        const StereoPoint s = triangulate(rig, l, r);
        const double dz = std::abs(s.rig.z() - rig_point.z());
        worst_ratio = std::max(worst_ratio, dz / depth_resolution(rig, rig_point.z()));
        sum_sq += (s.world - w).squaredNorm();
        ++n;
    }
    ASSERT_GT(n, 1500);
    EXPECT_LT(worst_ratio, 1.0);
    std::printf("parallel rig, +-0.25 px noise: worst depth error %.2f of eq. 11 step, 3-D RMS %.1f mm over %d points\n",
                worst_ratio, 1000 * std::sqrt(sum_sq / n), n);
}

TEST(Triangulate, CalibratedRigThroughDistortionAndRectification) {
    CalibratedRigModel m;
    m.width = 640;
    m.height = 480;
    m.left.K << 533, 0, 342, 0, 533, 235, 0, 0, 1;
    m.left.distortion = {-0.28, 0.09, 0.001, -0.0003, 0.0};
    m.right.K << 537, 0, 326, 0, 536, 250, 0, 0, 1;
    m.right.distortion = {-0.29, 0.11, 0.0004, 0.0002, 0.0};
    m.R = Eigen::AngleAxisd(0.006, Eigen::Vector3d(0.3, 1, 0.1).normalized()).toRotationMatrix();
    m.T = Eigen::Vector3d(-0.0998, 0.0012, -0.0009);
    StereoRig rig = StereoRig::calibrated(m, RigPose::looking_at({0, 1, 3}, {0, 1, 0}));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> lateral(-0.6, 0.6), depth(1.0, 3.0), noise(-0.25, 0.25);
    double worst_exact = 0.0, worst_ratio = 0.0;
    for (int k = 0; k < 300; ++k) {
        const Eigen::Vector3d rp(lateral(rng), lateral(rng), depth(rng));
        const StereoProjection p = project(rig, rig.rig_to_world(rp));
        if (!p.visible()) continue;
        const StereoPoint exact = triangulate(rig, p.left, p.right);
        worst_exact = std::max(worst_exact, (exact.rig - rp).norm());
        EXPECT_LT(std::abs(exact.row_mismatch_px), 1e-3);
        const StereoPoint noisy = triangulate(rig, p.left + Eigen::Vector2d(noise(rng), noise(rng)),
                                              p.right + Eigen::Vector2d(noise(rng), noise(rng)));
        worst_ratio = std::max(worst_ratio, std::abs(noisy.rig.z() - rp.z()) / depth_resolution(rig, rp.z()));
    }
    EXPECT_LT(worst_exact, 1e-5);  // metres: undistortion is iterative, so not exact to 1e-12
    EXPECT_LT(worst_ratio, 1.0);
}
