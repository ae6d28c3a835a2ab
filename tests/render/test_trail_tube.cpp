// Trails are drawn as one tube along their points: on every point of the path, as wide as the
// trail across bends too, nothing drawn farther than that from the path, and a gap where a point
// is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "huecap/render/renderer.hpp"

namespace {

using namespace huecap::render;

// Distance from p to the segment a-b (pixels).
double to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * d)).norm();
}

TEST(TrailTube, CoversItsPathAsWideAsTheTrailAndLeavesGapsAtMissingPoints) {
    const cv::Vec3b background(102, 77, 51);
    for (const bool layered : {false, true}) {
        RenderQuality q;
        q.layered = layered;
        Renderer renderer(q);
        const Camera cam = look_at({0, 0, 3}, {0, 0, 0}, 40, 320, 240);
        Scene scene;
        scene.ground.visible = false;
        scene.background = Colour(51 / 255.f, 77 / 255.f, 102 / 255.f);
        scene.lighting.directional = scene.lighting.specular = 0.f;
        scene.lighting.sky_ambient = scene.lighting.ground_ambient = 1.f;
        // A zigzag with a right-angle and a sharp bend, a repeated point, then a missing one.
        Polyline trail;
        trail.radius = 0.02;
        trail.colour = Colour(0.9f, 0.1f, 0.1f);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        trail.points = {{-0.8, -0.4, 0}, {-0.4, 0.2, 0}, {0.0, -0.4, 0}, {0.0, -0.4, 0}, {0.2, 0.4, 0},
                        {0.3, -0.3, 0},  {nan, nan, nan},  {0.6, 0.3, 0},  {0.8, -0.2, 0}};
        scene.trails.push_back(trail);
        const cv::Mat image = renderer.render(scene, cam);
        const double r_px = cam.fx * trail.radius / 3.0;

        std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> drawn;
        for (std::size_t i = 0; i + 1 < trail.points.size(); ++i)
            if (trail.points[i].allFinite() && trail.points[i + 1].allFinite())
                drawn.emplace_back(cam.project(trail.points[i]), cam.project(trail.points[i + 1]));
        ASSERT_EQ(drawn.size(), 6u);
        // On the path: the trail's colour at every point along every drawn segment.
        for (const auto& [a, b] : drawn)
            for (double t = 0; t <= 1.0; t += 0.05) {
                const Eigen::Vector2d p = a + t * (b - a);
                const cv::Vec3b c = image.at<cv::Vec3b>(int(std::lround(p.y())), int(std::lround(p.x())));
                EXPECT_GT(c[2], 180) << "layered " << layered << " at " << p.transpose();
                EXPECT_LT(c[1], 80) << "layered " << layered << " at " << p.transpose();
            }
        // Off the path: background beyond the tube's width (twice the radius at the sharp bend).
        int coloured = 0;
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x) {
                double d = std::numeric_limits<double>::infinity();
                for (const auto& [a, b] : drawn) d = std::min(d, to_segment(Eigen::Vector2d(x, y), a, b));
                const bool is_background = image.at<cv::Vec3b>(y, x) == background;
                if (d > 2 * r_px + 1.5) {
                    ASSERT_TRUE(is_background) << "layered " << layered << " at " << x << "," << y;
                }
                coloured += !is_background;
            }
        // Across the gap at the missing point: background halfway between its neighbours.
        const Eigen::Vector2d gap = 0.5 * (cam.project(trail.points[5]) + cam.project(trail.points[7]));
        EXPECT_EQ(image.at<cv::Vec3b>(int(std::lround(gap.y())), int(std::lround(gap.x()))), background);
        // About as many pixels as the path's length times the tube's width.
        double length = 0;
        for (const auto& [a, b] : drawn) length += (b - a).norm();
        EXPECT_NEAR(coloured, length * 2 * r_px, 0.25 * length * 2 * r_px) << "layered " << layered;
    }
}

}  // namespace
