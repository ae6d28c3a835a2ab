#include "huecap/detect/merged_blob_split.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace huecap {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed distance of p to the edge of a disc (negative inside).
double edge_distance(const Eigen::Vector2d& p, const Circle& c) { return (p - c.centre).norm() - c.radius; }

// The best single circle through the outline (algebraic fit, then Gauss-Newton on the
// geometric distance): what the blob would be as one marker.
double single_circle_rms(const std::vector<OutlinePoint>& outline) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const OutlinePoint& p : outline) {
        const Eigen::Vector3d row(p.at.x(), p.at.y(), 1.0);
        a += row * row.transpose();
        b += row * p.at.squaredNorm();
    }
    const Eigen::Vector3d s = a.ldlt().solve(b);  // x^2 + y^2 = s0 x + s1 y + s2
    Circle c{Eigen::Vector2d(0.5 * s.x(), 0.5 * s.y()), 0.0};
    c.radius = std::sqrt(std::max(0.0, s.z() + c.centre.squaredNorm()));
    refine_circle(outline, nullptr, 5, 0.0, c);  // a degenerate outline keeps the algebraic circle
    double sum = 0.0;
    for (const OutlinePoint& p : outline) sum += edge_distance(p.at, c) * edge_distance(p.at, c);
    return std::sqrt(sum / static_cast<double>(outline.size()));
}

// Runs (cyclic, in outline order) of outline points well inside a circle: where something hides it.
int hidden_runs(const std::vector<OutlinePoint>& outline, const DiscFit& disc, const DiscFitOptions& options) {
    const double depth = options.hidden_depth_px + options.hidden_depth_of_radius * disc.radius;
    const auto hidden = [&](std::size_t i) { return (outline[i].at - disc.centre).norm() < disc.radius - depth; };
    int runs = 0;
    for (std::size_t i = 0; i < outline.size(); ++i)
        runs += hidden(i) && !hidden((i + outline.size() - 1) % outline.size());
    return runs;
}

}  // namespace

double disc_overlap_area(const Eigen::Vector2d& c1, double r1, const Eigen::Vector2d& c2, double r2) {
    const double d = (c1 - c2).norm();
    if (d >= r1 + r2) return 0.0;
    if (d <= std::abs(r1 - r2)) return kPi * std::min(r1, r2) * std::min(r1, r2);
    const double a1 = std::acos(std::clamp((d * d + r1 * r1 - r2 * r2) / (2 * d * r1), -1.0, 1.0));
    const double a2 = std::acos(std::clamp((d * d + r2 * r2 - r1 * r1) / (2 * d * r2), -1.0, 1.0));
    const double k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2);
    return r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * std::sqrt(std::max(0.0, k));
}

MergedSplit fit_two_discs(const std::vector<OutlinePoint>& outline, const Eigen::Vector2d& centroid,
                          const Eigen::Vector2d& major_axis, double weight, const MergedSplitOptions& options) {
    MergedSplit out;
    if (outline.size() < 16 || !(weight > 0)) return out;
    // Start: two discs as wide as the blob, touching its two ends along the long axis.
    const Eigen::Vector2d u = major_axis.normalized(), v(-u.y(), u.x());
    double hi = -1e300, lo = 1e300, half_width = 0.0;
    for (const OutlinePoint& p : outline) {
        const Eigen::Vector2d d = p.at - centroid;
        hi = std::max(hi, d.dot(u));
        lo = std::min(lo, d.dot(u));
        half_width = std::max(half_width, std::abs(d.dot(v)));
    }
    if (!(half_width > 0.5)) return out;
    std::array<Circle, 2> c{Circle{centroid + (hi - half_width) * u, half_width},
                            Circle{centroid + (lo + half_width) * u, half_width}};
    // Gauss-Newton (lightly damped) on the distance to the union's edge; outliers left out after
    // the first rounds, once the discs are near.
    using Vector6d = Eigen::Matrix<double, 6, 1>;
    using Matrix6d = Eigen::Matrix<double, 6, 6>;
    struct Term {
        double jx, jy, r;
    };
    thread_local std::array<std::vector<Term>, 2> terms;  // per disc; reused, so no allocation once grown
    for (int it = 0; it < options.rounds; ++it) {
        // A point's residual depends on its nearer disc alone, so the normal equations are two
        // 3 x 3 blocks on the diagonal (the rest stays zero). The points' Jacobian rows
        // (jx, jy, -1) and residuals are listed per disc first, then each block is summed over
        // its list in outline order, in registers (summing into a block picked per point waits
        // on memory every point).
        // The distances to both centres side by side (one square root and one division for
        // two; each lane is edge_distance's arithmetic, so the same values).
        terms[0].clear();
        terms[1].clear();
        const Eigen::Array2d centre_x(c[0].centre.x(), c[1].centre.x()), centre_y(c[0].centre.y(), c[1].centre.y());
        const Eigen::Array2d radius(c[0].radius, c[1].radius);
        for (const OutlinePoint& p : outline) {
            const Eigen::Array2d dx = p.at.x() - centre_x, dy = p.at.y() - centre_y;
            const Eigen::Array2d len = (dx * dx + dy * dy).sqrt(), e = len - radius;
            const int k = e[0] <= e[1] ? 0 : 1;
            const double r = std::min(e[0], e[1]);
            if (it >= 3 && std::abs(r) > options.outlier_px) continue;
            if (len[k] < 1e-9) continue;
            const Eigen::Array2d j = -Eigen::Array2d(dx[k], dy[k]) / len[k];
            terms[static_cast<std::size_t>(k)].push_back({j[0], j[1], r});
        }
        // one disc explains no part of the outline
        if (terms[0].size() < 4 || terms[1].size() < 4) return out;
        Matrix6d jtj = Matrix6d::Zero();
        Vector6d jtr = Vector6d::Zero();
        for (int k = 0; k < 2; ++k) {
            CircleNormalSums sums;
            for (const Term& t : terms[static_cast<std::size_t>(k)]) sums.add(t.jx, t.jy, t.r);
            jtj.block<3, 3>(3 * k, 3 * k) = sums.jtj();
            jtr.segment<3>(3 * k) = sums.jtr();
        }
        jtj.diagonal().array() += 1e-3 * (1.0 + jtj.diagonal().array());
        const Vector6d step = jtj.ldlt().solve(-jtr);
        if (!step.allFinite()) return out;
        for (int k = 0; k < 2; ++k) {
            c[static_cast<std::size_t>(k)].centre += step.segment<2>(3 * k);
            c[static_cast<std::size_t>(k)].radius += step(3 * k + 2);
        }
        if (!(c[0].radius > 0.5 && c[1].radius > 0.5)) return out;
        if (step.norm() < 1e-4) break;
    }
    double sum = 0.0;
    std::array<std::array<bool, 72>, 2> bins{};  // 5 degrees each, around each disc's centre
    for (const OutlinePoint& p : outline) {
        const double e0 = edge_distance(p.at, c[0]), e1 = edge_distance(p.at, c[1]);
        const double r = std::min({e0, e1, options.outlier_px});
        sum += r * r;
        if (std::abs(r) >= options.outlier_px) continue;
        const std::size_t k = e0 <= e1 ? 0 : 1;
        const Eigen::Vector2d d = p.at - c[k].centre;
        bins[k][angle_bin_72(d.x(), d.y())] = true;
    }
    for (std::size_t k = 0; k < 2; ++k) out.arc_deg[k] = covered_arc_deg(bins[k]);
    out.rms_px = std::sqrt(sum / static_cast<double>(outline.size()));
    const double overlap = disc_overlap_area(c[0].centre, c[0].radius, c[1].centre, c[1].radius);
    const double union_area = kPi * (c[0].radius * c[0].radius + c[1].radius * c[1].radius) - overlap;
    for (std::size_t k = 0; k < 2; ++k) {
        out.centre[k] = c[k].centre;
        out.radius[k] = c[k].radius;
        out.area[k] = kPi * c[k].radius * c[k].radius - 0.5 * overlap;
    }
    const double small = std::min(c[0].radius, c[1].radius), large = std::max(c[0].radius, c[1].radius);
    const double separation = (c[0].centre - c[1].centre).norm();
    out.ok = out.rms_px <= options.max_rms_px && small >= options.min_radius_ratio * large &&
             small >= options.min_radius_px && separation >= options.min_separation_of_radius * large &&
             separation < c[0].radius + c[1].radius && std::min(out.arc_deg[0], out.arc_deg[1]) >= options.min_arc_deg &&
             std::abs(union_area - weight) <= options.max_area_error * weight;
    // The single circle last: most blobs tried fail a test above, and it costs as much as the
    // rounds of the union's fit.
    out.single_rms_px = out.ok ? single_circle_rms(outline) : std::numeric_limits<double>::quiet_NaN();
    out.ok = out.ok && out.single_rms_px >= options.min_improvement * out.rms_px;
    return out;
}

Eigen::Vector2d major_axis(const CoverageSums& s) {
    if (!(s.sw > 0)) return Eigen::Vector2d::UnitX();
    const double cx = s.sx / s.sw, cy = s.sy / s.sw;
    const double vxx = s.sxx / s.sw - cx * cx, vyy = s.syy / s.sw - cy * cy, vxy = s.sxy / s.sw - cx * cy;
    const double angle = 0.5 * std::atan2(2 * vxy, vxx - vyy);
    return {std::cos(angle), std::sin(angle)};
}

MergedSplit split_merged_outline(const std::vector<OutlinePoint>& outline, const Eigen::Vector2d& centroid,
                                 const Eigen::Vector2d& major_axis, double weight, const MergedSplitOptions& options) {
    MergedSplit split = fit_two_discs(outline, centroid, major_axis, weight, options);
    if (split.ok) {
        // One disc with one stretch of its outline hidden (a limb in front) explains it as well
        // or better: a partly hidden marker. The circle round two merged discs is hidden at both
        // waists, two stretches, or follows the outline less closely than the two discs do.
        // A limb across a marker hides two stretches too, but there the union, with three more
        // parameters, still follows the outline clearly less closely than the one disc (on
        // `huecap demo`'s walk 1.2-2.6 times the disc's RMS; two merged markers: at most 1.09).
        const DiscFitOptions disc_options;
        const DiscFit disc = fit_visible_disc(outline, disc_options);
        if (disc.ok) {
            const int runs = hidden_runs(outline, disc, disc_options);
            if ((disc.rms_px <= split.rms_px && runs == 1) ||
                (runs <= 2 && split.rms_px > options.max_rms_of_single_disc * disc.rms_px))
                split.ok = false;
        }
    }
    return split;
}

MergedSplit split_merged_blob(const BlobWindow& window, const CoverageSums& sums, const CoverageShape& shape,
                              MeasureWorkspace& ws, const MergedSplitOptions& options) {
    ws.outline.clear();
    ray_outline(ws.coverage, window.w, window.h, Eigen::Vector2d(window.x0, window.y0), shape.centre, kMergedOutlineRays,
                ws.outline);
    return split_merged_outline(ws.outline, shape.centre, major_axis(sums), shape.weight, options);
}

}  // namespace huecap
