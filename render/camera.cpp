#include "huecap/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"

namespace huecap::render {

Eigen::Vector2d Camera::project(const Eigen::Vector3d& world) const {
    const Eigen::Vector3d c = world_to_camera * world;
    if (!(c.z() > 0.0)) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    return {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
}

double Camera::depth(const Eigen::Vector3d& world) const { return (world_to_camera * world).z(); }

Eigen::Vector3d Camera::position() const { return world_to_camera.inverse().translation(); }

Eigen::Matrix4f Camera::gl_view() const {
    // OpenCV camera frame (y down, z forward) -> OpenGL eye frame (y up, z backward).
    Eigen::Matrix4d flip = Eigen::Vector4d(1, -1, -1, 1).asDiagonal();
    return (flip * world_to_camera.matrix()).cast<float>();
}

Eigen::Matrix4f Camera::gl_projection() const {
    // Derived so that NDC x = 2 (u + 0.5) / W - 1 and y = 1 - 2 (v + 0.5) / H, with (u, v)
    // from project(): pixel centres land on OpenGL fragment centres after the row flip on
    // read-back.
    const double W = width, H = height, n = near_plane, f = far_plane;
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = 2.0 * fx / W;
    p(0, 2) = 1.0 - 2.0 * (cx + 0.5) / W;
    p(1, 1) = 2.0 * fy / H;
    p(1, 2) = 2.0 * (cy + 0.5) / H - 1.0;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
    return p.cast<float>();
}

Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double vertical_fov_deg,
               int width, int height) {
    const Eigen::Vector3d forward = (target - eye).normalized();
    Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitY());
    if (!(right.norm() > 1e-9)) throw Error("camera looks straight up or down; cannot keep it level");
    right.normalize();
    const Eigen::Vector3d down = forward.cross(right);
    Camera cam;
    cam.width = width;
    cam.height = height;
    cam.fy = cam.fx = 0.5 * height / std::tan(0.5 * vertical_fov_deg * M_PI / 180.0);
    cam.cx = (width - 1) / 2.0;
    cam.cy = (height - 1) / 2.0;
    Eigen::Matrix3d r;
    r.row(0) = right.transpose();
    r.row(1) = down.transpose();
    r.row(2) = forward.transpose();
    cam.world_to_camera.linear() = r;
    cam.world_to_camera.translation() = -r * eye;
    return cam;
}

Camera frame_points(const std::vector<Eigen::Vector3d>& points, const ViewOptions& view, int width,
                    int height) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& p : points)
        if (p.allFinite()) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    if (!lo.allFinite()) throw Error("nothing to frame: every position is missing");
    const Eigen::Vector3d target = 0.5 * (lo + hi);
    const double radius = std::max(0.5 * (hi - lo).norm(), 0.25);
    const double half_v = 0.5 * view.vertical_fov_deg * M_PI / 180.0;
    const double half_h = std::atan(std::tan(half_v) * width / height);
    const double az = view.azimuth_deg * M_PI / 180.0, el = view.elevation_deg * M_PI / 180.0;
    const Eigen::Vector3d dir(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    double distance = view.distance;
    if (!(distance > 0)) {
        // The nearest eye on this ray that sees every point: a point at lateral offset x, height
        // y and depth z towards the eye (relative to the target) needs x / tan(half_h) + z.
        Eigen::Vector3d right = dir.cross(Eigen::Vector3d::UnitY());
        right = right.norm() > 1e-9 ? right.normalized() : Eigen::Vector3d::UnitX();
        const Eigen::Vector3d up = right.cross(dir).normalized();
        distance = 0.5 * radius;
        for (const auto& p : points) {
            if (!p.allFinite()) continue;
            const Eigen::Vector3d d = p - target;
            const double x = std::abs(d.dot(right)) * view.margin, y = std::abs(d.dot(up)) * view.margin;
            distance = std::max(distance, std::max(x / std::tan(half_h), y / std::tan(half_v)) + d.dot(dir));
        }
    }
    Camera cam = look_at(target + distance * dir, target, view.vertical_fov_deg, width, height);
    cam.near_plane = std::max(0.01, 0.02 * distance);
    cam.far_plane = distance * 10 + 50;
    return cam;
}

Camera follow(const Camera& framed, const Eigen::Vector3d& old_target, const Eigen::Vector3d& target) {
    Camera cam = framed;
    cam.world_to_camera.translation() -= framed.world_to_camera.linear() * (target - old_target);
    return cam;
}

}  // namespace huecap::render
