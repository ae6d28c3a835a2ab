#pragma once
// A pinhole camera as the renderer draws through it. Pixels follow OpenCV (x right, y down, the
// centre of pixel (0, 0) at (0, 0)) and so does the camera frame (x right, y down, z forward),
// so a point drawn by the renderer lands on exactly the pixel project() gives: the synthetic
// capture's ground truth and the stereo rig agree to rounding error.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace huecap::render {

struct Camera {
    int width = 640;
    int height = 480;
    double fx = 500.0, fy = 500.0;  // pixels
    double cx = 319.5, cy = 239.5;  // pixels
    // camera = world_to_camera * world (OpenCV camera frame).
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
    double near_plane = 0.05;  // metres
    double far_plane = 200.0;

    // Pixel of a world point; NaN when it is not in front of the camera.
    Eigen::Vector2d project(const Eigen::Vector3d& world) const;
    // Distance along the optical axis (camera z).
    double depth(const Eigen::Vector3d& world) const;
    Eigen::Vector3d position() const;

    // OpenGL matrices (column-major, camera looking down -z, y up) that reproduce project().
    Eigen::Matrix4f gl_view() const;
    Eigen::Matrix4f gl_projection() const;
};

// A camera at `eye` looking at `target`, world Y up, vertical field of view in degrees.
// Throws Error when target is straight above or below eye.
Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double vertical_fov_deg,
               int width, int height);

// How a viewer camera is placed around the action.
struct ViewOptions {
    double azimuth_deg = 30.0;   // around world Y, 0 = looking along -Z (from +Z towards the take)
    double elevation_deg = 15.0; // above the horizon
    double distance = 0.0;       // metres from the target; 0 frames the points
    double vertical_fov_deg = 40.0;
    double margin = 1.15;        // framing slack
};

// A camera that sees every point (the whole take, or one frame's body) with some margin.
// Non-finite points are ignored; throws Error when none is finite.
Camera frame_points(const std::vector<Eigen::Vector3d>& points, const ViewOptions& view, int width,
                    int height);
// The same camera moved so that its target is `target` (following the root).
Camera follow(const Camera& framed, const Eigen::Vector3d& old_target, const Eigen::Vector3d& target);

}  // namespace huecap::render
