#include "huecap/detect/synthetic_markers.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace huecap {
namespace {

// Integral of sqrt(r^2 - u^2) du.
double chord_integral(double u, double r) {
    u = std::clamp(u, -r, r);
    return 0.5 * (u * std::sqrt(std::max(0.0, r * r - u * u)) + r * r * std::asin(u / r));
}

// Area of the origin-centred disc of radius r with u <= x and v <= y.
double disc_corner_area(double x, double y, double r) {
    if (x <= -r || y <= -r) return 0.0;
    x = std::min(x, r);
    // Column u holds [-s, min(s, y)], s = sqrt(r^2 - u^2): length 2s where s <= y, y + s where
    // |y| < s, 0 where s < -y. |y| < s exactly for |u| < a.
    const double a = y >= r ? 0.0 : std::sqrt(std::max(0.0, r * r - y * y));
    auto full = [&](double lo, double hi) {  // integral of 2s, or 0 for y < 0
        if (hi <= lo) return 0.0;
        return y >= 0 ? 2.0 * (chord_integral(hi, r) - chord_integral(lo, r)) : 0.0;
    };
    auto partial = [&](double lo, double hi) {  // integral of y + s
        if (hi <= lo) return 0.0;
        return y * (hi - lo) + chord_integral(hi, r) - chord_integral(lo, r);
    };
    if (y >= r) return 2.0 * (chord_integral(x, r) - chord_integral(-r, r));
    return full(-r, std::min(x, -a)) + partial(-a, std::min(x, a)) + full(a, x);
}

std::array<double, 3> shaded(const std::array<std::uint8_t, 3>& srgb, double brightness) {
    return {srgb[0] * brightness, srgb[1] * brightness, srgb[2] * brightness};
}

}  // namespace

double disc_box_area(const Eigen::Vector2d& c, double r, double x0, double y0, double x1, double y1) {
    x0 -= c.x();
    x1 -= c.x();
    y0 -= c.y();
    y1 -= c.y();
    return disc_corner_area(x1, y1, r) - disc_corner_area(x0, y1, r) - disc_corner_area(x1, y0, r) +
           disc_corner_area(x0, y0, r);
}

std::vector<std::array<std::uint8_t, 3>> distractor_colours() {
    return {{255, 100, 0},  // orange: between yellow and red
            {255, 140, 0},  // dark orange
            {0, 150, 255},  // azure: between blue and cyan
            {0, 255, 170},  // spring green: between cyan and green
            {150, 0, 255},  // violet: a purple beside magenta
            {255, 0, 110},  // rose: a purple on the red side
            {198, 134, 66}, // tanned skin
            {224, 172, 145}};
}

cv::Mat render_synthetic_markers(const SyntheticImageSpec& spec, std::vector<SyntheticMarkerTruth>* truth) {
    const int W = spec.width, H = spec.height;
    // Linear-in-8-bit accumulation buffer, R G B per pixel.
    std::vector<double> img(static_cast<size_t>(W) * H * 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            // A gentle vertical gradient so the background is not one colour.
            const double g = 0.85 + 0.3 * y / std::max(1, H - 1);
            for (int ch = 0; ch < 3; ++ch) img[3 * (static_cast<size_t>(y) * W + x) + ch] = spec.background[ch] * g;
        }
    const Eigen::Vector3d light = spec.light_dir.normalized();

    // Bodies: 4 x 4 supersampled coverage, brightness falling across the ellipse.
    const auto draw_body = [&](const SyntheticBody& b) {
        const double ca = std::cos(b.angle_rad), sa = std::sin(b.angle_rad);
        const double reach = std::max(b.semi_axes_px.x(), b.semi_axes_px.y()) + 1;
        const int x0 = std::max(0, static_cast<int>(b.centre_px.x() - reach)), x1 = std::min(W - 1, static_cast<int>(b.centre_px.x() + reach));
        const int y0 = std::max(0, static_cast<int>(b.centre_px.y() - reach)), y1 = std::min(H - 1, static_cast<int>(b.centre_px.y() + reach));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                int inside = 0;
                for (int sy = 0; sy < 4; ++sy)
                    for (int sx = 0; sx < 4; ++sx) {
                        const double px = x - 0.375 + 0.25 * sx - b.centre_px.x(), py = y - 0.375 + 0.25 * sy - b.centre_px.y();
                        const double u = (ca * px + sa * py) / b.semi_axes_px.x(), v = (-sa * px + ca * py) / b.semi_axes_px.y();
                        inside += u * u + v * v <= 1.0;
                    }
                if (!inside) continue;
                const double alpha = inside / 16.0;
                const double px = x - b.centre_px.x(), py = y - b.centre_px.y();
                const double u = (ca * px + sa * py) / b.semi_axes_px.x();
                const double brightness = spec.min_brightness + (1.0 - spec.min_brightness) * std::clamp(0.5 - 0.5 * u, 0.0, 1.0);
                const auto colour = shaded(b.srgb, brightness);
                double* p = &img[3 * (static_cast<size_t>(y) * W + x)];
                for (int ch = 0; ch < 3; ++ch) p[ch] = alpha * colour[ch] + (1 - alpha) * p[ch];
            }
    };
    for (const auto& b : spec.bodies) draw_body(b);

    // Spheres far to near, each as its exact disc coverage.
    std::vector<const SyntheticSphere*> order;
    for (const auto& s : spec.spheres)
        if (s.centre_mm.z() > s.radius_mm) order.push_back(&s);
    std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->centre_mm.z() > b->centre_mm.z(); });
    if (truth) truth->clear();
    for (const SyntheticSphere* s : order) {
        const Eigen::Vector2d c(spec.principal_px.x() + spec.focal_px * s->centre_mm.x() / s->centre_mm.z(),
                                spec.principal_px.y() + spec.focal_px * s->centre_mm.y() / s->centre_mm.z());
        const double r = spec.focal_px * s->radius_mm / s->centre_mm.z();
        const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - r - 1))), x1 = std::min(W - 1, static_cast<int>(std::ceil(c.x() + r + 1)));
        const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - r - 1))), y1 = std::min(H - 1, static_cast<int>(std::ceil(c.y() + r + 1)));
        double area = 0, mx = 0, my = 0;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const double alpha = disc_box_area(c, r, x - 0.5, y - 0.5, x + 0.5, y + 0.5);
                if (alpha <= 0) continue;
                area += alpha;
                mx += alpha * x;
                my += alpha * y;
                // Lambert shading at the pixel centre (pulled onto the disc for edge pixels).
                Eigen::Vector2d d = (Eigen::Vector2d(x, y) - c) / r;
                if (d.norm() > 0.999) d *= 0.999 / d.norm();
                const Eigen::Vector3d normal(d.x(), d.y(), -std::sqrt(1.0 - d.squaredNorm()));
                const double lambert = std::max(0.0, normal.dot(light));
                const auto colour = shaded(s->srgb, spec.min_brightness + (1.0 - spec.min_brightness) * lambert);
                double* p = &img[3 * (static_cast<size_t>(y) * W + x)];
                for (int ch = 0; ch < 3; ++ch) p[ch] = alpha * colour[ch] + (1 - alpha) * p[ch];
            }
        if (truth && area > 0) {
            SyntheticMarkerTruth t;
            t.centre_px = c;
            t.coverage_centroid_px = {mx / area, my / area};
            t.radius_px = r;
            t.visible_area_px = area;
            t.colour_class = s->colour_class;
            t.clipped = c.x() - r < -0.5 || c.y() - r < -0.5 || c.x() + r > W - 0.5 || c.y() + r > H - 0.5;
            truth->push_back(t);
        }
    }

    for (const auto& b : spec.occluders) draw_body(b);

    cv::Mat out(H, W, CV_8UC3);
    std::mt19937 rng(spec.seed);
    std::normal_distribution<double> noise(0.0, spec.noise_sigma);
    for (int y = 0; y < H; ++y) {
        std::uint8_t* row = out.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
            const double* p = &img[3 * (static_cast<size_t>(y) * W + x)];
            for (int ch = 0; ch < 3; ++ch) {
                const double v = p[ch] + (spec.noise_sigma > 0 ? noise(rng) : 0.0);
                row[3 * x + (2 - ch)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));  // BGR
            }
        }
    }
    return out;
}

SyntheticImageSpec random_marker_scene(const MarkerColourSet& colours, int width, int height, std::uint32_t seed,
                                       const RandomSceneOptions& o) {
    SyntheticImageSpec spec;
    spec.width = width;
    spec.height = height;
    spec.focal_px = 1.25 * width;
    spec.principal_px = {(width - 1) / 2.0, (height - 1) / 2.0};
    spec.seed = seed;
    std::mt19937 rng(seed * 2654435761u + 12345u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double scale = width / 640.0;
    if (o.bodies) {
        spec.bodies.push_back({{0.5 * width, 0.55 * height}, {0.12 * width, 0.3 * height}, 0.1, {150, 150, 150}});
        spec.bodies.push_back({{0.32 * width, 0.5 * height}, {0.04 * width, 0.22 * height}, 0.4, {224, 172, 145}});
        spec.bodies.push_back({{0.7 * width, 0.5 * height}, {0.04 * width, 0.22 * height}, -0.4, {198, 134, 66}});
        spec.bodies.push_back({{0.5 * width, 0.92 * height}, {0.2 * width, 0.04 * height}, 0.0, {35, 35, 35}});
    }
    const auto distractors = distractor_colours();
    const int total = o.markers + o.distractors;
    // A jittered grid with room for the largest sphere in every cell.
    const int cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(total * double(width) / height))));
    const int rows = std::max(1, (total + cols - 1) / cols);
    const double cell_w = double(width) / cols, cell_h = double(height) / rows;
    std::vector<int> cells(cols * rows);
    for (size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<int>(i);
    std::shuffle(cells.begin(), cells.end(), rng);
    std::vector<Eigen::Vector3d> discs;  // u, v, r of everything placed
    auto free_at = [&](double u, double v, double r_px) {
        for (const auto& d : discs)
            if (std::hypot(u - d.x(), v - d.y()) < r_px + d.z() + 3) return false;
        return true;
    };
    auto place = [&](double u, double v, double r_px, const std::array<std::uint8_t, 3>& srgb, int cls) {
        discs.emplace_back(u, v, r_px);
        SyntheticSphere s;
        const double z = 2000.0 + 3000.0 * unit(rng);
        s.centre_mm = {(u - spec.principal_px.x()) * z / spec.focal_px, (v - spec.principal_px.y()) * z / spec.focal_px, z};
        s.radius_mm = r_px * z / spec.focal_px;
        s.srgb = srgb;
        s.colour_class = cls;
        spec.spheres.push_back(s);
    };
    for (int i = 0; i < total && i < static_cast<int>(cells.size()); ++i) {
        const double max_r = std::min({o.max_radius_px * scale, 0.4 * cell_w - 2, 0.4 * cell_h - 2});
        const double r = o.min_radius_px + (std::max(o.min_radius_px, max_r) - o.min_radius_px) * unit(rng);
        const int cx = cells[i] % cols, cy = cells[i] / cols;
        const double slack_x = std::max(0.0, cell_w - 2 * r - 4), slack_y = std::max(0.0, cell_h - 2 * r - 4);
        const double u = cx * cell_w + r + 2 + slack_x * unit(rng), v = cy * cell_h + r + 2 + slack_y * unit(rng);
        if (i < o.markers) {
            const int k = i % static_cast<int>(colours.classes.size());
            place(u, v, r, colours.classes[k].display_srgb, k);
        } else {
            place(u, v, r, distractors[(i - o.markers) % distractors.size()], -1);
        }
    }
    // Markers across the border: centre 0.2 .. 0.8 radii outside the left, right or top edge.
    for (int i = 0; i < o.edge_markers; ++i) {
        const int k = (i + 1) % static_cast<int>(colours.classes.size());
        for (int attempt = 0; attempt < 50; ++attempt) {
            const double r = 6.0 * scale + 4.0 * unit(rng);
            const double out = (0.2 + 0.6 * unit(rng)) * r;
            const double along = 0.15 + 0.7 * unit(rng);
            const int side = i % 3;
            const double u = side == 0 ? -out : side == 1 ? width - 1 + out : along * width;
            const double v = side == 2 ? -out : along * height;
            if (!free_at(u, v, r)) continue;
            place(u, v, r, colours.classes[k].display_srgb, k);
            break;
        }
    }
    return spec;
}

}  // namespace huecap
