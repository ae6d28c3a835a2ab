#include "shape_layer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace huecap::render::detail {

namespace {

// Screen extent (pixels of the camera's own size) of boxes in camera coordinates. A box wholly
// in front of the near plane projects inside the projection of its corners (a convex shape's
// image is the hull of its corners' images); one that reaches the plane may cover anything.
struct ScreenExtent {
    const Camera& camera;
    double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
    bool whole = false;

    void add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
        if (!lo.allFinite() || !hi.allFinite()) return;  // not drawn
        if (!(lo.z() > camera.near_plane)) {
            whole = true;
            return;
        }
        for (double x : {lo.x(), hi.x()})
            for (double y : {lo.y(), hi.y()})
                for (double z : {lo.z(), hi.z()}) {
                    const double u = camera.fx * x / z + camera.cx, v = camera.fy * y / z + camera.cy;
                    u0 = std::min(u0, u);
                    u1 = std::max(u1, u);
                    v0 = std::min(v0, v);
                    v1 = std::max(v1, v);
                }
    }
    void add_ball(const Eigen::Vector3d& world, double radius) {
        const Eigen::Vector3d c = camera.world_to_camera * world;
        const Eigen::Vector3d r = Eigen::Vector3d::Constant(std::abs(radius));
        add_box(c - r, c + r);
    }
};

}  // namespace

cv::Rect shape_screen_rect(const Scene& scene, const Camera& camera, int scale, int margin_px, double below) {
    ScreenExtent e{camera};
    auto low = [&](double y) { return !(y >= below); };  // NaN counts: add_box drops it
    for (const auto& s : scene.spheres)
        if (low(s.centre.y() - s.radius)) e.add_ball(s.centre, s.radius);
    for (const auto& c : scene.capsules)
        if (low(std::min(c.a.y(), c.b.y()) - c.radius)) {
            e.add_ball(c.a, c.radius);
            e.add_ball(c.b, c.radius);
        }
    for (const auto& t : scene.trails) {  // tubes up to twice as wide across bends (tube_along)
        bool reaches = false;
        for (const auto& p : t.points) reaches = reaches || low(p.y() - 2 * t.radius);
        if (reaches)
            for (const auto& p : t.points) e.add_ball(p, 2 * t.radius);
    }
    for (const auto& b : scene.boxes)
        if (low(b.pose.translation().y() - b.half_size.norm())) e.add_ball(b.pose.translation(), b.half_size.norm());
    for (const auto& m : scene.meshes) {
        if (m.positions.empty()) continue;
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        double lowest = std::numeric_limits<double>::infinity();
        for (const auto& p : m.positions) {
            const Eigen::Vector3d c = camera.world_to_camera * p.cast<double>();
            lo = lo.cwiseMin(c);
            hi = hi.cwiseMax(c);
            lowest = std::min(lowest, double(p.y()));
        }
        if (low(lowest)) e.add_box(lo, hi);
    }
    const int width = camera.width * scale, height = camera.height * scale;
    if (e.whole) return {0, 0, width, height};
    if (!(e.u0 <= e.u1)) return {};
    // Pixel k of the scaled image spans camera pixels [k / scale - 0.5, (k + 1) / scale - 0.5].
    auto first = [&](double p) { return std::floor(std::max(-1.0, (p + 0.5) * scale)) - margin_px; };
    auto last = [&](double p) { return std::floor(std::min(1e6, (p + 0.5) * scale)) + margin_px; };
    const int x0 = static_cast<int>(std::max(0.0, first(e.u0))), y0 = static_cast<int>(std::max(0.0, first(e.v0)));
    const int x1 = static_cast<int>(std::min(width - 1.0, last(e.u1)));
    const int y1 = static_cast<int>(std::min(height - 1.0, last(e.v1)));
    if (x0 > x1 || y0 > y1) return {};
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

void lay_over(cv::Mat& backdrop, const cv::Mat& layer) {
    CV_Assert(backdrop.type() == CV_8UC3 && layer.type() == CV_8UC4 && backdrop.size() == layer.size());
    for (int y = 0; y < layer.rows; ++y) {
        unsigned char* out = backdrop.ptr<unsigned char>(y);
        const unsigned char* in = layer.ptr<unsigned char>(y);
        for (int x = 0; x < layer.cols; ++x, out += 3, in += 4) {
            const unsigned keep = 255u - in[3];
            for (int c = 0; c < 3; ++c) {
                // round(out * keep / 255) without a division: exact for products up to 255^2.
                const unsigned t = out[c] * keep + 128u;
                const unsigned v = in[c] + ((t + (t >> 8)) >> 8);
                out[c] = static_cast<unsigned char>(std::min(v, 255u));
            }
        }
    }
}

}  // namespace huecap::render::detail
