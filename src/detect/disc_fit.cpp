#include "huecap/detect/disc_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace huecap {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The unit directions of `rays` evenly spread rays, ray k at angle 2 pi k / rays: worked out once
// per count and thread (the detector asks for two counts, thousands of times a second).
const std::vector<Eigen::Vector2d>& ray_directions(int rays) {
    thread_local std::deque<std::vector<Eigen::Vector2d>> tables;  // a deque keeps references
    for (const auto& t : tables)
        if (static_cast<int>(t.size()) == rays) return t;
    std::vector<Eigen::Vector2d>& t = tables.emplace_back();
    for (int k = 0; k < rays; ++k) {
        const double angle = 2 * kPi * k / rays;
        t.emplace_back(std::cos(angle), std::sin(angle));
    }
    return t;
}

// Each point's normal: across the chord to its neighbours, facing the same side as `outward`
// (the ray's direction), which it replaces; kept where the neighbours coincide.
void set_outline_normals(OutlinePoint* outline, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector2d& before = outline[(k + n - 1) % n].at;
        const Eigen::Vector2d& after = outline[(k + 1) % n].at;
        Eigen::Vector2d normal(after.y() - before.y(), before.x() - after.x());
        if (normal.norm() < 1e-9) continue;  // keep the ray's direction
        normal.normalize();
        if (normal.dot(outline[k].outward) < 0) normal = -normal;
        outline[k].outward = normal;
    }
}

constexpr double kRayStep = 0.5;  // pixels between samples along a ray
constexpr int kEmptyToEnd = 6;    // samples in a row with no coverage (3 px) end the blob

// A coverage map copied into doubles with a border of zeros, one pixel before and two after
// (see ray_outline): `at` pixel (x, y) of the map is at[(y + 1) * stride + x + 1].
struct PaddedCoverage {
    const double* at;
    int stride, width, height;
};

// How far along the ray from `start` (map coordinates) in direction `u` the coverage adds up to.
// Coverage between pixel centres is bilinear, 0 outside the map; samples stay within
// [-1, width] x [-1, height] (the loop stops there), so every tap is inside the padded copy and
// truncation after the correction is the floor.
double ray_extent(const PaddedCoverage& map, const Eigen::Vector2d& start, const Eigen::Vector2d& u, double reach) {
    double extent = 0.0;
    int empty = 0;
    for (double s = 0.5 * kRayStep; s < reach && empty < kEmptyToEnd; s += kRayStep) {
        const Eigen::Vector2d q = start + s * u;
        if (q.x() < -1 || q.y() < -1 || q.x() > map.width || q.y() > map.height) break;
        int x0 = static_cast<int>(q.x()), y0 = static_cast<int>(q.y());
        x0 -= x0 > q.x();
        y0 -= y0 > q.y();
        const double fx = q.x() - x0, fy = q.y() - y0;
        const double* p = map.at + static_cast<std::ptrdiff_t>(y0 + 1) * map.stride + (x0 + 1);
        const double c = (1 - fy) * ((1 - fx) * p[0] + fx * p[1]) + fy * ((1 - fx) * p[map.stride] + fx * p[map.stride + 1]);
        extent += kRayStep * c;
        empty = c > 0.0 ? 0 : empty + 1;
    }
    return extent;
}

#if defined(__SSE2__)
// ray_extent of two rays at once, one in each lane: lane by lane the same operations on the
// same values, so the same extents to the last bit. A lane whose ray has ended adds nothing and
// reads a tap that exists; the loop ends when both have.
void ray_extent_pair(const PaddedCoverage& map, const Eigen::Vector2d& start, const Eigen::Vector2d& u0,
                     const Eigen::Vector2d& u1, double reach, double& extent0, double& extent1) {
    const __m128d start_x = _mm_set1_pd(start.x()), start_y = _mm_set1_pd(start.y());
    const __m128d ux = _mm_set_pd(u1.x(), u0.x()), uy = _mm_set_pd(u1.y(), u0.y());
    const __m128d low = _mm_set1_pd(-1.0), high_x = _mm_set1_pd(map.width), high_y = _mm_set1_pd(map.height);
    const __m128d one = _mm_set1_pd(1.0), step = _mm_set1_pd(kRayStep), zero = _mm_setzero_pd();
    __m128d extent = zero;
    int live = 3;  // bit l: lane l's ray goes on
    std::array<int, 2> empty{0, 0};
    for (double s = 0.5 * kRayStep; s < reach; s += kRayStep) {
        const __m128d sv = _mm_set1_pd(s);
        const __m128d qx = _mm_add_pd(start_x, _mm_mul_pd(sv, ux)), qy = _mm_add_pd(start_y, _mm_mul_pd(sv, uy));
        const __m128d outside = _mm_or_pd(_mm_or_pd(_mm_cmplt_pd(qx, low), _mm_cmplt_pd(qy, low)),
                                          _mm_or_pd(_mm_cmpgt_pd(qx, high_x), _mm_cmpgt_pd(qy, high_y)));
        live &= ~_mm_movemask_pd(outside);
        if (!live) break;
        // The floor: truncate, then one less where that went up.
        __m128d x0 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(qx)), y0 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(qy));
        x0 = _mm_sub_pd(x0, _mm_and_pd(_mm_cmpgt_pd(x0, qx), one));
        y0 = _mm_sub_pd(y0, _mm_and_pd(_mm_cmpgt_pd(y0, qy), one));
        alignas(16) double xs[2], ys[2];
        _mm_store_pd(xs, x0);
        _mm_store_pd(ys, y0);
        const double* p[2];
        for (int l = 0; l < 2; ++l)
            p[l] = live >> l & 1 ? map.at + static_cast<std::ptrdiff_t>(static_cast<int>(ys[l]) + 1) * map.stride +
                                       (static_cast<int>(xs[l]) + 1)
                                 : map.at;
        const __m128d p00 = _mm_set_pd(p[1][0], p[0][0]), p01 = _mm_set_pd(p[1][1], p[0][1]);
        const __m128d p10 = _mm_set_pd(p[1][map.stride], p[0][map.stride]);
        const __m128d p11 = _mm_set_pd(p[1][map.stride + 1], p[0][map.stride + 1]);
        const __m128d fx = _mm_sub_pd(qx, x0), fy = _mm_sub_pd(qy, y0);
        const __m128d gx = _mm_sub_pd(one, fx), gy = _mm_sub_pd(one, fy);
        const __m128d c = _mm_add_pd(_mm_mul_pd(gy, _mm_add_pd(_mm_mul_pd(gx, p00), _mm_mul_pd(fx, p01))),
                                     _mm_mul_pd(fy, _mm_add_pd(_mm_mul_pd(gx, p10), _mm_mul_pd(fx, p11))));
        const __m128d counted = live == 3 ? _mm_castsi128_pd(_mm_set1_epi32(-1))
                                          : _mm_castsi128_pd(_mm_set_epi64x(live & 2 ? -1 : 0, live & 1 ? -1 : 0));
        extent = _mm_add_pd(extent, _mm_and_pd(_mm_mul_pd(step, c), counted));
        const int covered = _mm_movemask_pd(_mm_cmpgt_pd(c, zero));
        for (int l = 0; l < 2; ++l) {
            if (!(live >> l & 1)) continue;
            empty[static_cast<std::size_t>(l)] = covered >> l & 1 ? 0 : empty[static_cast<std::size_t>(l)] + 1;
            if (empty[static_cast<std::size_t>(l)] >= kEmptyToEnd) live &= ~(1 << l);
        }
        if (!live) break;
    }
    alignas(16) double e[2];
    _mm_store_pd(e, extent);
    extent0 = e[0];
    extent1 = e[1];
}
#endif

}  // namespace

void ray_outline(const std::vector<float>& coverage, int width, int height, const Eigen::Vector2d& origin,
                 const Eigen::Vector2d& centre, int rays, std::vector<OutlinePoint>& outline) {
    // The copy lives on the stack for windows up to 61 x 61 pixels (markers up to about 26
    // pixels across the radius), so a detection allocates nothing for it.
    const int padded_w = width + 3;
    const std::size_t padded_size = static_cast<std::size_t>(padded_w) * (height + 3);
    std::array<double, 4096> on_stack;
    std::vector<double> on_heap;
    double* padded = on_stack.data();
    if (padded_size > on_stack.size()) {
        on_heap.resize(padded_size);
        padded = on_heap.data();
    }
    std::fill_n(padded, padded_size, 0.0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            padded[static_cast<std::size_t>(y + 1) * padded_w + x + 1] = coverage[static_cast<std::size_t>(y * width + x)];
    const PaddedCoverage map{padded, padded_w, width, height};
    const Eigen::Vector2d start = centre - origin;
    const double reach = std::hypot(width, height);
    const std::size_t first = outline.size();
    const std::vector<Eigen::Vector2d>& directions = ray_directions(rays);
    // Coverage summed along a ray is the distance to where it falls to one half, however blurred
    // the edge (video halves the colour resolution) as long as the blur is symmetric.
    const auto add = [&](const Eigen::Vector2d& u, double extent) { outline.push_back({centre + extent * u, u}); };
    std::size_t k = 0;
#if defined(__SSE2__)
    for (; k + 1 < directions.size(); k += 2) {
        double extent0 = 0.0, extent1 = 0.0;
        ray_extent_pair(map, start, directions[k], directions[k + 1], reach, extent0, extent1);
        add(directions[k], extent0);
        add(directions[k + 1], extent1);
    }
#endif
    for (; k < directions.size(); ++k) add(directions[k], ray_extent(map, start, directions[k], reach));
    set_outline_normals(outline.data() + first, outline.size() - first);
}

void every_other_ray(const std::vector<OutlinePoint>& outline, std::vector<OutlinePoint>& half) {
    const std::size_t n = outline.size() / 2;
    const std::vector<Eigen::Vector2d>& directions = ray_directions(static_cast<int>(n));
    half.resize(n);
    for (std::size_t k = 0; k < n; ++k) half[k] = {outline[2 * k].at, directions[k]};
    set_outline_normals(half.data(), n);
}

namespace {

bool holds(const Circle& c, const Eigen::Vector2d& p) { return (p - c.centre).norm() <= c.radius * (1 + 1e-9) + 1e-9; }

Circle diametral(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return {0.5 * (a + b), 0.5 * (a - b).norm()}; }

Circle through(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const Eigen::Vector2d ab = b - a, ac = c - a;
    const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
    if (std::abs(d) < 1e-12) {  // collinear: the widest pair spans them
        Circle best = diametral(a, b);
        for (const Circle& k : {diametral(a, c), diametral(b, c)})
            if (k.radius > best.radius) best = k;
        return best;
    }
    const Eigen::Vector2d o(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                            ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm());
    const Eigen::Vector2d centre = a + o / d;
    return {centre, (a - centre).norm()};
}

// Smallest circle holding every point (incremental construction: expected linear time when the
// points come in no particular order, so an outline, which runs round the blob, is visited with
// a stride coprime to its length).
Circle smallest_enclosing(const std::vector<OutlinePoint>& outline) {
    const std::size_t n = outline.size();
    std::size_t stride = n / 2 + 1;
    while (std::gcd(stride, n) != 1) ++stride;
    const auto p = [&](std::size_t i) -> const Eigen::Vector2d& { return outline[(i * stride) % n].at; };
    Circle c{p(0), 0.0};
    for (std::size_t i = 1; i < n; ++i) {
        if (holds(c, p(i))) continue;
        c = {p(i), 0.0};
        for (std::size_t j = 0; j < i; ++j) {
            if (holds(c, p(j))) continue;
            c = diametral(p(i), p(j));
            for (std::size_t k = 0; k < j; ++k)
                if (!holds(c, p(k))) c = through(p(i), p(j), p(k));
        }
    }
    return c;
}

}  // namespace

bool refine_circle(const std::vector<OutlinePoint>& outline, const std::uint8_t* use, int max_steps, double stop_step,
                   Circle& circle) {
    for (int it = 0; it < max_steps; ++it) {
        CircleNormalSums sums;
        int used = 0;
        for (std::size_t k = 0; k < outline.size(); ++k) {
            if (use && !use[k]) continue;
            const Eigen::Vector2d d = outline[k].at - circle.centre;
            const double len = d.norm();
            if (len < 1e-9) continue;
            const Eigen::Array2d j = -d.array() / len;  // both in one packed division
            sums.add(j[0], j[1], len - circle.radius);
            ++used;
        }
        if (used < 3) return false;
        const Eigen::Vector3d step = sums.jtj().ldlt().solve(-sums.jtr());
        if (!step.allFinite()) return false;
        circle.centre += step.head<2>();
        circle.radius += step.z();
        if (step.norm() < stop_step) break;
    }
    return true;
}

double covered_arc_deg(const std::array<bool, 72>& bins) {
    // The longest run of empty bins, cyclic: one pass over the bins twice round (a run is at
    // most all 72).
    int longest_gap = 0, gap = 0;
    for (std::size_t k = 0; k < 2 * bins.size(); ++k) {
        gap = bins[k % bins.size()] ? 0 : gap + 1;
        longest_gap = std::max(longest_gap, std::min(gap, 72));
    }
    return 5.0 * (72 - longest_gap);
}

namespace {

// Where atan2(y, x) falls among the 72 bins, before truncation.
double bin_position(double angle) { return std::min(71.0, (angle + kPi) / (2 * kPi) * 72); }

// edge[k]: the smallest angle whose bin_position is k or more (k = 1..71), found by bisection over
// the doubles; bin_position is non-decreasing (rounding is monotone), so an angle's bin is the k
// with edge[k] <= angle < edge[k + 1].
const std::array<double, 73>& bin_edges() {
    static const std::array<double, 73> edges = [] {
        std::array<double, 73> e{};
        e[0] = -std::numeric_limits<double>::infinity();
        e[72] = std::numeric_limits<double>::infinity();
        for (int k = 1; k < 72; ++k) {
            double below = -4.0, at = 4.0;  // bin_position(below) < k <= bin_position(at)
            for (;;) {
                const double mid = below + 0.5 * (at - below);
                if (!(mid > below && mid < at)) break;
                (bin_position(mid) >= k ? at : below) = mid;
            }
            e[static_cast<std::size_t>(k)] = at;
        }
        return e;
    }();
    return edges;
}

// atan(z) for 0 <= z <= 1 (Abramowitz and Stegun 4.4.49, error below 2e-8 rad).
double atan_unit(double z) {
    const double z2 = z * z;
    return z * (1.0 + z2 * (-0.3333314528 + z2 * (0.1999355085 + z2 * (-0.1420889944 + z2 * (0.1065626393 + z2 * (-0.0752896400 +
                z2 * (0.0429096138 + z2 * (-0.0161657367 + z2 * 0.0028662257))))))));
}

}  // namespace

std::size_t angle_bin_72(double x, double y) {
    // atan2's value lies within the polynomial's angle +- a margin (50 times its error): when
    // that bracket is inside one bin, so is atan2's value.
    constexpr double kMargin = 1e-6;
    const double ax = std::abs(x), ay = std::abs(y);
    if (ax > 0 || ay > 0) {
        double a = atan_unit(std::min(ax, ay) / std::max(ax, ay));
        if (ay > ax) a = 0.5 * kPi - a;
        if (x < 0) a = kPi - a;
        a = std::copysign(a, y);  // the sign of a zero y too, as atan2 takes it
        const std::array<double, 73>& edge = bin_edges();
        const auto k = static_cast<std::size_t>(std::clamp((a + kPi) * (72 / (2 * kPi)), 0.0, 71.0));
        if (edge[k] <= a - kMargin && a + kMargin < edge[k + 1]) return k;
    }
    return static_cast<std::size_t>(bin_position(std::atan2(y, x)));
}

DiscFit fit_visible_disc(const std::vector<OutlinePoint>& outline, const DiscFitOptions& options) {
    DiscFit fit;
    if (outline.size() < 8) return fit;
    Circle circle = smallest_enclosing(outline);
    const double min_cos = std::cos(options.max_normal_angle_deg * kPi / 180.0);
    double inside = 0.0;
    const auto on_circle = [&](const Circle& k, const OutlinePoint& p) {
        const Eigen::Vector2d d = p.at - k.centre;
        const double len = d.norm(), r = len - k.radius;
        return r >= -inside && r <= options.outside_tolerance_px && len > 1e-9 && p.outward.dot(d) >= min_cos * len;
    };
    // Which points are on the circle a round began with (asked once per round, not per step).
    std::array<std::uint8_t, 128> on_stack{};
    std::vector<std::uint8_t> on_heap;
    std::uint8_t* on = on_stack.data();
    if (outline.size() > on_stack.size()) {
        on_heap.resize(outline.size());
        on = on_heap.data();
    }
    for (int round = 0; round < options.rounds; ++round) {
        const Circle from = circle;
        inside = std::max(options.inside_tolerance_px,
                          std::ldexp(options.first_inside_tolerance_px + options.first_inside_tolerance_of_radius * circle.radius, -round));
        for (std::size_t k = 0; k < outline.size(); ++k) on[k] = on_circle(from, outline[k]);
        // Gauss-Newton on the geometric distance, over the points on the circle this round began with.
        if (!refine_circle(outline, on, 5, 1e-4, circle)) return fit;
        if (!(circle.radius > 0)) return fit;
        if ((circle.centre - from.centre).norm() < 1e-3 && std::abs(circle.radius - from.radius) < 1e-3 &&
            inside <= options.inside_tolerance_px)
            break;
    }

    // How the points on the final circle spread: their count, distance and angular span.
    std::array<bool, 72> bins{};  // 5 degrees each
    double sum_sq = 0.0;
    const double hidden_depth = options.hidden_depth_px + options.hidden_depth_of_radius * circle.radius;
    for (const OutlinePoint& p : outline) {
        fit.hidden += (p.at - circle.centre).norm() < circle.radius - hidden_depth;
        if (!on_circle(circle, p)) continue;
        const Eigen::Vector2d d = p.at - circle.centre;
        const double r = d.norm() - circle.radius;
        sum_sq += r * r;
        ++fit.inliers;
        bins[angle_bin_72(d.x(), d.y())] = true;
    }
    if (fit.inliers == 0) return fit;
    fit.centre = circle.centre;
    fit.radius = circle.radius;
    fit.rms_px = std::sqrt(sum_sq / fit.inliers);
    fit.arc_deg = covered_arc_deg(bins);
    fit.ok = fit.inliers >= 8 && fit.arc_deg >= 150.0 && fit.rms_px < 0.5;
    return fit;
}

}  // namespace huecap
