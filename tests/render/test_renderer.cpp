// The renderer draws what the camera model says: shapes land on the pixels project() gives,
// markers in their colours, background where nothing is.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/core.hpp>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/render/body_scene.hpp"
#include "huecap/render/renderer.hpp"

namespace {

using namespace huecap;
using namespace huecap::render;

// Centroid of the pixels within `radius` of `near` whose colour is close to `colour` in
// chromaticity (normalised RGB) and saturated, as a detector would take them.
bool colour_centroid(const cv::Mat& bgr, const Eigen::Vector2d& near, double radius, const Colour& colour,
                     Eigen::Vector2d& centroid, int& count) {
    const Eigen::Vector3d want = colour.cast<double>() / colour.cast<double>().sum();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    count = 0;
    for (int y = std::max(0, int(near.y() - radius)); y <= std::min(bgr.rows - 1, int(near.y() + radius)); ++y)
        for (int x = std::max(0, int(near.x() - radius)); x <= std::min(bgr.cols - 1, int(near.x() + radius)); ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            const Eigen::Vector3d rgb(p[2], p[1], p[0]);
            const double chroma = rgb.maxCoeff() - rgb.minCoeff();
            if (chroma < 60 || rgb.sum() <= 0) continue;
            if ((rgb / rgb.sum() - want).norm() > 0.08) continue;
            sum += Eigen::Vector2d(x, y);
            ++count;
        }
    if (count == 0) return false;
    centroid = sum / count;
    return true;
}

// Background of exact 8-bit values; flat light, so colours are unshaded (geometry tests).
Scene empty_scene(bool flat_light = true) {
    Scene scene;
    scene.ground.visible = false;
    scene.background = Colour(51 / 255.f, 77 / 255.f, 102 / 255.f);
    if (flat_light) {
        scene.lighting.directional = 0.f;
        scene.lighting.specular = 0.f;
        scene.lighting.sky_ambient = scene.lighting.ground_ambient = 1.f;
    }
    return scene;
}

TEST(Renderer, SphereLandsWhereTheCameraProjectsIt) {
    Renderer renderer;
    Camera cam = look_at({0.3, 1.2, 4.0}, {0, 1, 0}, 40, 320, 240);
    // Off-centre and at a sub-pixel place, so that a half-pixel convention error would show.
    const Eigen::Vector3d centre(0.63, 1.37, -0.2);
    Scene scene = empty_scene();
    scene.spheres.push_back({centre, 0.08, Colour(0.9f, 0.1f, 0.1f), true});
    const cv::Mat image = renderer.render(scene, cam);
    ASSERT_EQ(image.cols, 320);
    ASSERT_EQ(image.rows, 240);
    const Eigen::Vector2d expected = cam.project(centre);
    Eigen::Vector2d got;
    int n = 0;
    ASSERT_TRUE(colour_centroid(image, expected, 20, scene.spheres[0].colour, got, n));
    EXPECT_GT(n, 30);
    EXPECT_LT((got - expected).norm(), 0.1) << "expected " << expected.transpose() << " got " << got.transpose();
}

TEST(Renderer, SupersamplingKeepsTheGeometry) {
    RenderQuality q;
    q.supersample = 3;
    q.msaa_samples = 1;
    Renderer renderer(q);
    Camera cam = look_at({0, 1.5, 3.0}, {0, 1, 0}, 45, 200, 150);
    const Eigen::Vector3d centre(-0.41, 0.77, 0.13);
    Scene scene = empty_scene();
    scene.spheres.push_back({centre, 0.06, Colour(0.1f, 0.2f, 0.9f), true});
    const cv::Mat image = renderer.render(scene, cam);
    Eigen::Vector2d got;
    int n = 0;
    ASSERT_TRUE(colour_centroid(image, cam.project(centre), 15, scene.spheres[0].colour, got, n));
    // A half-pixel convention slip between the sizes would be 1/3 px here.
    EXPECT_LT((got - cam.project(centre)).norm(), 0.15);
}

TEST(Renderer, KnownPoseCoversJointsShowsMarkersAndLeavesBackground) {
    Renderer renderer;
    Clip walk = builtin_walk({30.0, 1.0});
    std::vector<Eigen::Isometry3d> world;
    world_transforms(walk, 10, world);
    std::vector<Eigen::Vector3d> joints;
    for (const auto& t : world) joints.push_back(t.translation());

    Camera cam = look_at(joints[0] + Eigen::Vector3d(1.2, 0.2, 3.2), joints[0], 50, 320, 240);
    Scene scene = empty_scene(false);  // shaded, as a viewer sees it
    std::vector<std::string> names;
    for (const auto& j : walk.skeleton.joints) names.push_back(j.name);
    std::vector<double> balls;
    for (const auto& n : names) balls.push_back(n.find("toe") == std::string::npos ? 0.04 : 0.0);
    BodyStyle style;
    style.joints = false;
    add_body(scene, walk.skeleton, world, style, balls);
    const std::vector<Colour> colours = marker_display_colours(names);
    std::vector<Eigen::Vector3d> marker_positions;
    std::vector<Colour> marker_colours;
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i].find("toe") == std::string::npos) {
            marker_positions.push_back(joints[i]);
            marker_colours.push_back(colours[i]);
        }
    add_markers(scene, marker_positions, marker_colours, 0.04);
    const cv::Mat image = renderer.render(scene, cam);
    const cv::Vec3b bg(102, 77, 51);

    // Every joint's projection is drawn on.
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Eigen::Vector2d p = cam.project(joints[j]);
        ASSERT_TRUE(p.x() >= 0 && p.y() >= 0 && p.x() < 320 && p.y() < 240) << names[j];
        EXPECT_NE(image.at<cv::Vec3b>(int(std::lround(p.y())), int(std::lround(p.x()))), bg) << names[j];
    }
    // Markers seen whole are centred on their projection within a pixel, in their colour.
    const auto visibility = renderer.marker_visibility(scene, cam);
    ASSERT_EQ(visibility.size(), marker_positions.size());
    int checked = 0;
    for (std::size_t m = 0; m < marker_positions.size(); ++m) {
        if (visibility[m].fraction() < 0.9) {
            std::cout << "marker " << m << " partly hidden: " << visibility[m].fraction() << "\n";
            continue;
        }
        const Eigen::Vector2d p = cam.project(marker_positions[m]);
        Eigen::Vector2d got;
        int n = 0;
        ASSERT_TRUE(colour_centroid(image, p, 8, marker_colours[m], got, n)) << m;
        EXPECT_LT((got - p).norm(), 1.0) << "marker " << m << " expected " << p.transpose() << " got " << got.transpose();
        ++checked;
    }
    EXPECT_GE(checked, 10);
    // Background where nothing is drawn: the corners, and a band above the head.
    for (cv::Point c : {cv::Point(0, 0), cv::Point(319, 0), cv::Point(0, 239), cv::Point(319, 239)})
        EXPECT_EQ(image.at<cv::Vec3b>(c), bg);
    double top = 1e9;
    for (const auto& j : joints) top = std::min(top, cam.project(j).y());
    for (int y = 0; y < int(top) - 30; ++y)
        for (int x = 0; x < 320; x += 7) ASSERT_EQ(image.at<cv::Vec3b>(y, x), bg) << x << "," << y;
}

TEST(Renderer, VisibilityCountsOcclusion) {
    Renderer renderer;
    Camera cam = look_at({0, 1, 5}, {0, 1, 0}, 40, 240, 180);
    Scene scene = empty_scene();
    scene.spheres.push_back({{-0.5, 1, 0}, 0.1, Colour(1, 0, 0), true});  // in the open
    scene.spheres.push_back({{0.5, 1, 0}, 0.1, Colour(0, 1, 0), true});   // behind a box
    scene.spheres.push_back({{0.0, 1, 0}, 0.1, Colour(0, 0, 1), true});   // half behind a box
    Box wall;
    wall.pose.translation() = Eigen::Vector3d(0.5, 1, 1);
    wall.half_size = Eigen::Vector3d(0.2, 0.2, 0.02);
    scene.boxes.push_back(wall);
    Box half;
    half.pose.translation() = Eigen::Vector3d(0.1 + 0.0, 1, 1);
    half.half_size = Eigen::Vector3d(0.1, 0.3, 0.02);
    scene.boxes.push_back(half);
    const auto v = renderer.marker_visibility(scene, cam);
    ASSERT_EQ(v.size(), 3u);
    // Whole silhouette: a disc of radius f r / sqrt(d^2 - r^2) pixels (to a few per cent).
    const double d = (Eigen::Vector3d(-0.5, 1, 0) - cam.position()).norm();
    const double r_px = cam.fx * 0.1 / std::sqrt(d * d - 0.01);
    EXPECT_NEAR(v[0].total_pixels, M_PI * r_px * r_px, 0.05 * M_PI * r_px * r_px);
    EXPECT_NEAR(v[0].fraction(), 1.0, 1e-9);
    EXPECT_EQ(v[1].visible_pixels, 0.0);
    EXPECT_GT(v[1].total_pixels, 0.8 * M_PI * r_px * r_px);
    EXPECT_GT(v[2].fraction(), 0.3);
    EXPECT_LT(v[2].fraction(), 0.7);
}

TEST(Renderer, GroundGridIsDrawnBelowTheHorizonOnly) {
    Renderer renderer;
    Camera cam = look_at({0, 1.6, 4}, {0, 1.2, 0}, 50, 200, 150);
    Scene scene;
    scene.background = Colour(1, 1, 1);
    const cv::Mat image = renderer.render(scene, cam);
    EXPECT_EQ(image.at<cv::Vec3b>(2, 100), cv::Vec3b(255, 255, 255));  // sky
    EXPECT_NE(image.at<cv::Vec3b>(147, 100), cv::Vec3b(255, 255, 255)); // floor
}

}  // namespace
