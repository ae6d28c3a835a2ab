#include "huecap/track/template_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "huecap/stereo/assignment.hpp"

namespace huecap {

namespace {

Eigen::Matrix3d yaw_matrix(double yaw) {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Similarity with a rotation about Y only (the actor stands upright) minimising the squared
// distances of the pairs; keeps the previous yaw and scale with fewer than 3 pairs.
void fit_pairs(const std::vector<Eigen::Vector3d>& rest, const std::vector<Eigen::Vector3d>& seen,
               const AlignmentOptions& o, TemplateFit& fit) {
    const std::size_t n = rest.size();
    if (n == 0) return;
    Eigen::Vector3d rest_mean = Eigen::Vector3d::Zero(), seen_mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        rest_mean += rest[i] / static_cast<double>(n);
        seen_mean += seen[i] / static_cast<double>(n);
    }
    if (n >= 3) {
        double c = 0, s = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector3d a = rest[i] - rest_mean, b = seen[i] - seen_mean;
            c += b.x() * a.x() + b.z() * a.z();
            s += b.x() * a.z() - b.z() * a.x();
        }
        if (std::abs(c) + std::abs(s) > 1e-12) fit.yaw_rad = std::atan2(s, c);
        const Eigen::Matrix3d R = yaw_matrix(fit.yaw_rad);
        double num = 0, den = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector3d a = rest[i] - rest_mean, b = seen[i] - seen_mean;
            num += b.dot(R * a);
            den += a.squaredNorm();
        }
        if (den > 1e-12) fit.scale = std::clamp(num / den, o.min_scale, o.max_scale);
    }
    fit.translation = seen_mean - fit.scale * yaw_matrix(fit.yaw_rad) * rest_mean;
}

// One colour class at a time, each marker to at most one point within reach.
void assign(const TrackerModel& model, const std::vector<FramePoint>& points, const AlignmentOptions& o,
            TemplateFit& fit) {
    std::map<int, std::pair<std::vector<int>, std::vector<int>>> classes;
    for (std::size_t m = 0; m < model.markers.size(); ++m)
        classes[model.markers[m].colour_class].first.push_back(static_cast<int>(m));
    for (std::size_t p = 0; p < points.size(); ++p) {
        const auto it = classes.find(points[p].colour_class);
        if (it != classes.end()) it->second.second.push_back(static_cast<int>(p));
    }
    fit.point_of_marker.assign(model.markers.size(), -1);
    fit.labelled = 0;
    double sse = 0;
    const double reach2 = o.max_distance_m * o.max_distance_m;
    for (const auto& [cls, sides] : classes) {
        const auto& [ms, ps] = sides;
        if (ps.empty()) continue;
        Eigen::MatrixXd cost(static_cast<Eigen::Index>(ms.size()), static_cast<Eigen::Index>(ps.size()));
        for (std::size_t a = 0; a < ms.size(); ++a) {
            const Eigen::Vector3d placed = fit.place(model.markers[static_cast<std::size_t>(ms[a])].rest_position);
            for (std::size_t b = 0; b < ps.size(); ++b) {
                const double d2 = (points[static_cast<std::size_t>(ps[b])].position - placed).squaredNorm();
                cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = d2 < reach2 ? d2 : kForbidden;
            }
        }
        const std::vector<int> match = assign_min_cost(cost, reach2);
        for (std::size_t a = 0; a < ms.size(); ++a) {
            if (match[a] < 0) continue;
            fit.point_of_marker[static_cast<std::size_t>(ms[a])] = ps[static_cast<std::size_t>(match[a])];
            sse += cost(static_cast<Eigen::Index>(a), match[a]);
            ++fit.labelled;
        }
    }
    fit.rms_m = fit.labelled > 0 ? std::sqrt(sse / fit.labelled) : 0.0;
}

}  // namespace

Eigen::Vector3d TemplateFit::place(const Eigen::Vector3d& rest) const {
    return scale * yaw_matrix(yaw_rad) * rest + translation;
}

TemplateFit align_template(const TrackerModel& model, const std::vector<FramePoint>& points,
                           const AlignmentOptions& o) {
    TemplateFit best;
    best.point_of_marker.assign(model.markers.size(), -1);
    std::vector<int> usable;
    for (std::size_t p = 0; p < points.size(); ++p)
        for (const TrackerMarker& m : model.markers)
            if (m.colour_class == points[p].colour_class) {
                usable.push_back(static_cast<int>(p));
                break;
            }
    if (usable.size() < 3) return best;
    Eigen::Vector3d seen_mean = Eigen::Vector3d::Zero(), rest_mean = Eigen::Vector3d::Zero();
    for (int p : usable) seen_mean += points[static_cast<std::size_t>(p)].position / static_cast<double>(usable.size());
    for (const TrackerMarker& m : model.markers) rest_mean += m.rest_position / static_cast<double>(model.markers.size());

    bool have_best = false;
    for (int step = 0; step < o.yaw_steps; ++step) {
        TemplateFit fit;
        fit.yaw_rad = 2 * M_PI * step / o.yaw_steps;
        fit.translation = seen_mean - yaw_matrix(fit.yaw_rad) * rest_mean;
        for (int it = 0; it < o.iterations; ++it) {
            assign(model, points, o, fit);
            std::vector<Eigen::Vector3d> rest, seen;
            for (std::size_t m = 0; m < model.markers.size(); ++m)
                if (fit.point_of_marker[m] >= 0) {
                    rest.push_back(model.markers[m].rest_position);
                    seen.push_back(points[static_cast<std::size_t>(fit.point_of_marker[m])].position);
                }
            fit_pairs(rest, seen, o, fit);
        }
        assign(model, points, o, fit);
        const bool better = !have_best || fit.labelled > best.labelled ||
                            (fit.labelled == best.labelled && fit.rms_m < best.rms_m);
        if (better) {
            best = fit;
            have_best = true;
        }
    }
    best.yaw_rad = std::remainder(best.yaw_rad, 2 * M_PI);
    return best;
}

namespace {

void labelled_pairs(const TrackerModel& model, const std::vector<Eigen::Vector3d>& labelled,
                    std::vector<Eigen::Vector3d>& rest, std::vector<Eigen::Vector3d>& seen) {
    for (std::size_t m = 0; m < model.markers.size() && m < labelled.size(); ++m)
        if (labelled[m].allFinite()) {
            rest.push_back(model.markers[m].rest_position);
            seen.push_back(labelled[m]);
        }
}

void finish_fit(const std::vector<Eigen::Vector3d>& rest, const std::vector<Eigen::Vector3d>& seen, TemplateFit& fit) {
    fit.labelled = static_cast<int>(rest.size());
    double sse = 0;
    for (std::size_t i = 0; i < rest.size(); ++i) sse += (fit.place(rest[i]) - seen[i]).squaredNorm();
    fit.rms_m = rest.empty() ? 0.0 : std::sqrt(sse / static_cast<double>(rest.size()));
}

}  // namespace

TemplateFit fit_template(const TrackerModel& model, const std::vector<Eigen::Vector3d>& labelled,
                         const AlignmentOptions& o) {
    TemplateFit fit;
    fit.point_of_marker.assign(model.markers.size(), -1);
    std::vector<Eigen::Vector3d> rest, seen;
    labelled_pairs(model, labelled, rest, seen);
    fit_pairs(rest, seen, o, fit);
    finish_fit(rest, seen, fit);
    return fit;
}

TemplateFit fit_template_translation(const TrackerModel& model, const std::vector<Eigen::Vector3d>& labelled,
                                     double yaw_rad, double scale) {
    TemplateFit fit;
    fit.point_of_marker.assign(model.markers.size(), -1);
    fit.yaw_rad = yaw_rad;
    fit.scale = scale;
    std::vector<Eigen::Vector3d> rest, seen;
    labelled_pairs(model, labelled, rest, seen);
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < rest.size(); ++i) offset += seen[i] - scale * yaw_matrix(yaw_rad) * rest[i];
    if (!rest.empty()) fit.translation = offset / static_cast<double>(rest.size());
    finish_fit(rest, seen, fit);
    return fit;
}

}  // namespace huecap
