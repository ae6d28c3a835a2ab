// The synthetic images' ground truth: the analytic disc coverage is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detector_fixture.hpp"

using namespace huecap;

TEST(SyntheticMarkers, DiscCoverageIsExact) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int k = 0; k < 30; ++k) {
        const Eigen::Vector2d c(20 + u(rng), 20 + u(rng));
        const double r = 1.3 + 0.5 * k;
        double area = 0, mx = 0, my = 0;
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 60; ++x) {
                const double a = disc_box_area(c, r, x - 0.5, y - 0.5, x + 0.5, y + 0.5);
                ASSERT_GE(a, -1e-12);
                ASSERT_LE(a, 1.0 + 1e-12);
                area += a;
                mx += a * x;
                my += a * y;
            }
        EXPECT_NEAR(area, M_PI * r * r, 1e-9 * r * r) << r;
        if (r < 19) {  // fully inside the grid: coverage at pixel centres puts the centroid near the centre
            EXPECT_NEAR(mx / area, c.x(), 0.02) << r;
            EXPECT_NEAR(my / area, c.y(), 0.02) << r;
        }
    }
    // One pixel against fine numerical integration, for a disc edge cutting it obliquely.
    const Eigen::Vector2d c(0.3, -0.2);
    const double r = 2.1;
    long inside = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = 1.5 + (i + 0.5) / n, y = 0.5 + (j + 0.5) / n;
            inside += (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y()) <= r * r;
        }
    EXPECT_NEAR(disc_box_area(c, r, 1.5, 0.5, 2.5, 1.5), static_cast<double>(inside) / n / n, 1e-5);
}

TEST(SyntheticMarkers, TruthCoversWhatIsDrawn) {
    SyntheticImageSpec spec;
    spec.noise_sigma = 0;
    spec.bodies.clear();
    SyntheticSphere s;
    s.centre_mm = {100.0, -50.0, 2000.0};
    s.radius_mm = 20.0;
    s.srgb = {220, 20, 20};
    s.colour_class = 0;
    spec.spheres.push_back(s);
    std::vector<SyntheticMarkerTruth> truth;
    const cv::Mat image = render_synthetic_markers(spec, &truth);
    ASSERT_EQ(truth.size(), 1u);
    EXPECT_NEAR(truth[0].centre_px.x(), spec.principal_px.x() + 800.0 * 100 / 2000, 1e-9);
    EXPECT_NEAR(truth[0].centre_px.y(), spec.principal_px.y() - 800.0 * 50 / 2000, 1e-9);
    EXPECT_NEAR(truth[0].radius_px, 8.0, 1e-12);
    EXPECT_NEAR(truth[0].visible_area_px, M_PI * 64, 1e-6);
    EXPECT_LT((truth[0].coverage_centroid_px - truth[0].centre_px).norm(), 0.02);
    EXPECT_FALSE(truth[0].clipped);
    const cv::Vec3b centre = image.at<cv::Vec3b>(static_cast<int>(std::lround(truth[0].centre_px.y())),
                                                 static_cast<int>(std::lround(truth[0].centre_px.x())));
    EXPECT_GT(centre[2], 100);  // red channel (BGR)
    EXPECT_LT(centre[0], 40);
}
