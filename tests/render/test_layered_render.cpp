// The layered pass (RenderQuality::layered: background and ground kept per camera, the shapes
// drawn at 2 x 2 the size inside their screen rectangle, averaged and laid over them) draws the
// whole-frame pass's picture, over a family of poses, cameras and image sizes: its backdrop that
// of the multisampled pass but along the ground's far edge (blended in the shader instead), its
// shapes those of the supersampled pass.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/render/body_scene.hpp"
#include "huecap/render/renderer.hpp"

namespace {

using namespace huecap;
using namespace huecap::render;

RenderQuality quality(bool layered) {
    RenderQuality q;
    q.sphere_segments = 24;
    q.layered = layered;
    return q;
}

// The walk at frame f as a viewer shows it: body, joint balls, marker balls, a trail of the left
// ankle over the frames before, and a box standing on the floor.
Scene walk_scene(const Clip& walk, int f) {
    std::vector<Eigen::Isometry3d> world;
    world_transforms(walk, f, world);
    Scene scene;
    BodyStyle style;
    style.max_radius_per_height = 0.017;
    add_body(scene, walk.skeleton, world, style);
    std::vector<std::string> names;
    std::vector<Eigen::Vector3d> joints;
    for (int j = 0; j < walk.joint_count(); ++j) {
        names.push_back(walk.skeleton.joints[j].name);
        joints.push_back(world[j].translation());
    }
    add_markers(scene, joints, marker_display_colours(names), 0.03);
    Polyline trail;
    trail.radius = 0.006;
    trail.colour = Colour(0.9f, 0.2f, 0.1f);
    for (int g = std::max(0, f - 25); g <= f; ++g) trail.points.push_back(world_positions(walk, g)[walk.skeleton.find("l_ankle")]);
    scene.trails.push_back(trail);
    Box box;
    box.pose.translation() = joints[0] + Eigen::Vector3d(0.8, 0.0, -0.5);
    box.pose.translation().y() = 0.2;
    box.half_size = Eigen::Vector3d(0.2, 0.2, 0.3);
    box.colour = Colour(0.3f, 0.6f, 0.4f);
    scene.boxes.push_back(box);
    scene.ground.centre = Eigen::Vector3d(joints[0].x(), 0.0, joints[0].z());
    scene.ground.half_extent = 30.0;
    return scene;
}

// Largest difference of any channel, per pixel.
cv::Mat difference(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    std::vector<cv::Mat> channels;
    cv::split(d, channels);
    cv::Mat out = cv::max(cv::max(channels[0], channels[1]), channels[2]);
    return out;
}

// The reference renderers: the whole-frame pass with 4x MSAA (the layered pass's backdrop is
// its background and ground) and with 2 x 2 supersampling (the layered pass's shapes are its).
struct Reference {
    Renderer multisampled{quality(false)};
    Renderer supersampled{[] {
        RenderQuality q = quality(false);
        q.msaa_samples = 1;
        q.supersample = 2;
        return q;
    }()};
};

// The layered backdrop is the whole-frame pass's within two levels but along the ground's far
// edge (at most a few pixels a column); with the shapes, the layered picture differs from the
// supersampled whole-frame one by no more than their backdrops differ (within a pixel: where a
// shape's edge crosses a difference it changes with it) and 8 levels (where a shape's edge
// crosses a grid line or the far edge, the supersampled pass shades the backdrop under each
// quarter of the pixel; a shape missing or a pixel out of place changes 50 and more).
void expect_same_picture(Reference& reference, Renderer& layered, const Scene& scene, const Camera& cam,
                         const std::string& what) {
    Scene empty = scene;
    empty.spheres.clear();
    empty.capsules.clear();
    empty.trails.clear();
    empty.boxes.clear();
    empty.meshes.clear();
    const cv::Mat backdrop = layered.render(empty, cam);
    EXPECT_LE(cv::countNonZero(difference(reference.multisampled.render(empty, cam), backdrop) > 2), 3 * cam.width)
        << what;
    cv::Mat allowed;
    cv::dilate(difference(reference.supersampled.render(empty, cam), backdrop), allowed, cv::Mat::ones(3, 3, CV_8U));
    const cv::Mat d = difference(reference.supersampled.render(scene, cam), layered.render(scene, cam));
    cv::Mat excess;
    cv::subtract(d, allowed, excess);  // saturates at 0
    double worst = 0;
    cv::Point at;
    cv::minMaxLoc(excess, nullptr, &worst, nullptr, &at);
    EXPECT_LE(worst, 8.0) << what << ": at pixel " << at;
    // The shapes are there: they change the picture where the reference has them.
    EXPECT_GT(cv::countNonZero(difference(reference.supersampled.render(scene, cam), backdrop) > 8), 0) << what;
}

TEST(LayeredRender, MatchesTheWholeFramePassOnPosesCamerasAndSizes) {
    const Clip walk = builtin_walk();
    Reference reference;
    Renderer layered(quality(true));
    int scenes = 0;
    for (int f : {0, 23, 61}) {
        const Scene scene = walk_scene(walk, f);
        std::vector<Eigen::Vector3d> points;
        for (const auto& s : scene.spheres) points.push_back(s.centre);
        for (double azimuth : {-70.0, 30.0, 160.0})
            for (double elevation : {12.0, 55.0})
                for (auto [w, h] : {std::pair{320, 240}, std::pair{250, 180}}) {
                    ViewOptions view;
                    view.azimuth_deg = azimuth;
                    view.elevation_deg = elevation;
                    // Framed, and closer than framed: the body then runs off the image's edges.
                    for (double closer : {1.0, 0.45}) {
                        Camera cam = frame_points(points, view, w, h);
                        if (closer < 1.0) {
                            const Eigen::Vector3d eye = cam.position(), target = points[0];
                            cam = look_at(target + closer * (eye - target), target, view.vertical_fov_deg, w, h);
                            cam.near_plane = 0.05;
                        }
                        expect_same_picture(reference, layered, scene, cam,
                                            "frame " + std::to_string(f) + " azimuth " + std::to_string(azimuth) +
                                                " elevation " + std::to_string(elevation) + " size " +
                                                std::to_string(w) + "x" + std::to_string(h) + " closer " +
                                                std::to_string(closer));
                        ++scenes;
                    }
                }
    }
    EXPECT_EQ(scenes, 72);
}

TEST(LayeredRender, ShapeThroughTheNearPlaneAndNothingInView) {
    Reference reference;
    Renderer layered(quality(true));
    Camera cam = look_at({0, 1.0, 3.0}, {0, 1.0, 0}, 50, 200, 150);
    Scene scene;
    // A capsule from behind the camera to in front of it, and a ball behind it only.
    scene.capsules.push_back({{0.1, 0.9, 4.0}, {0.3, 0.8, 1.0}, 0.05, Colour(0.8f, 0.3f, 0.2f)});
    scene.spheres.push_back({{0, 1, 5}, 0.2, Colour(0.2f, 0.3f, 0.9f), true});
    expect_same_picture(reference, layered, scene, cam, "through the near plane");
    scene.capsules.clear();  // nothing in view: the backdrop alone
    scene.spheres.clear();
    EXPECT_EQ(cv::norm(difference(layered.render(scene, cam), reference.multisampled.render(scene, cam)), cv::NORM_INF), 0.0);
}

// The kept backdrop follows what it shows: a renderer that drew another camera, background or
// ground before draws the same picture as a fresh one.
TEST(LayeredRender, BackdropFollowsCameraBackgroundAndGround) {
    const Clip walk = builtin_walk();
    Renderer kept(quality(true));
    const Scene scene = walk_scene(walk, 30);
    const Camera a = look_at({1, 1.6, 4}, {0, 1, 0}, 45, 240, 180);
    const Camera b = look_at({-2, 1.2, 3}, {0, 1, 0}, 45, 240, 180);
    Scene other_background = scene;
    other_background.background = Colour(0.3f, 0.2f, 0.1f);
    Scene other_ground = scene;
    other_ground.ground.spacing = 0.3;
    Scene moved_ground = scene;
    moved_ground.ground.centre.x() += 29.0;  // its edge comes into view
    std::vector<std::pair<const Scene*, const Camera*>> sequence{
        {&scene, &a}, {&scene, &b}, {&other_background, &b}, {&other_ground, &b}, {&moved_ground, &b}, {&scene, &a}};
    for (std::size_t i = 0; i < sequence.size(); ++i) {
        Renderer fresh(quality(true));
        const cv::Mat expected = fresh.render(*sequence[i].first, *sequence[i].second);
        const cv::Mat got = kept.render(*sequence[i].first, *sequence[i].second);
        EXPECT_EQ(cv::norm(difference(expected, got), cv::NORM_INF), 0.0) << "step " << i;
    }
}

}  // namespace
