#include "huecap/track/body_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <map>

#include "huecap/error.hpp"

namespace huecap {

namespace {

// A marker hangs off the trunk when its parent sits on the body's midline (|x| below this in
// the rest pose, x the actor's left) and it sits clearly to one side.
constexpr double kMidline_m = 0.05;
constexpr double kSideOffset_m = 0.07;
constexpr double kWrongSide_m = 0.03;  // how far across its midline marker a sided marker may be

Eigen::Vector3d at(const std::vector<FramePoint>& points, int p) { return points[static_cast<std::size_t>(p)].position; }

}  // namespace

BodyCheck::BodyCheck(TrackerModel model, BodyCheckOptions options) : model_(std::move(model)), options_(options) {
    model_.validate();
    const std::size_t n = model_.markers.size();
    grandparent_.assign(n, -1);
    side_.assign(n, 0);
    midline_anchor_.assign(n, -1);
    rest_length_.assign(n, std::numeric_limits<double>::quiet_NaN());
    learnt_.resize(n);
    for (std::size_t m = 0; m < n; ++m) {
        const int p = model_.markers[m].parent;
        if (p < 0) continue;
        const TrackerMarker& parent = model_.markers[static_cast<std::size_t>(p)];
        grandparent_[m] = parent.parent;
        rest_length_[m] = (model_.markers[m].rest_position - parent.rest_position).norm();
    }
    // The trunk: midline markers and the markers hanging off them (shoulders, hips), where the
    // rest pose placed on the body puts them within a few centimetres in any pose.
    on_trunk_.assign(n, 0);
    for (std::size_t m = 0; m < n; ++m) {
        const int p = model_.markers[m].parent;
        const auto midline = [&](int k) { return std::abs(model_.markers[static_cast<std::size_t>(k)].rest_position.x()) < kMidline_m; };
        on_trunk_[m] = midline(static_cast<int>(m)) || (p >= 0 && midline(p));
    }
    // Markers within two bones of a midline marker (shoulders, elbows, hips, knees) keep to their
    // side of it; the ends of the limbs (wrists, ankles) may cross over.
    for (std::size_t m = 0; m < n; ++m) {
        int anchor = model_.markers[m].parent;
        if (anchor >= 0 && std::abs(model_.markers[static_cast<std::size_t>(anchor)].rest_position.x()) >= kMidline_m)
            anchor = model_.markers[static_cast<std::size_t>(anchor)].parent;
        if (anchor < 0 || std::abs(model_.markers[static_cast<std::size_t>(anchor)].rest_position.x()) >= kMidline_m) continue;
        const double offset = model_.markers[m].rest_position.x() - model_.markers[static_cast<std::size_t>(anchor)].rest_position.x();
        if (std::abs(offset) < kSideOffset_m) continue;
        side_[m] = offset > 0 ? 1 : -1;
        midline_anchor_[m] = anchor;
    }
}

void BodyCheck::bone(std::size_t m, const FramePoint& a, const FramePoint& b, double scale, double& length,
                     double& tolerance) const {
    const BoneLength& l = learnt_[m];
    if (l.frames >= options_.learn_min_frames) {
        length = l.mean;
        tolerance = std::max(options_.bone_tolerance_m, 3.0 * l.std_dev());
    } else {
        length = scale * rest_length_[m];
        tolerance = options_.bone_tolerance_m + options_.prior_fraction * length +
                    options_.depth_sigma_px * (a.depth_resolution_m + b.depth_resolution_m);
    }
}

double BodyCheck::bone_cost(std::size_t m, const FramePoint& a, const FramePoint& b, double scale) const {
    double length = 0, tolerance = 1;
    bone(m, a, b, scale, length, tolerance);
    const double r = ((a.position - b.position).norm() - length) / tolerance;
    return std::min(r * r, options_.max_bone_cost);
}

double BodyCheck::gap_parent_cost(std::size_t m, const FramePoint& a, const std::vector<Eigen::Vector3d>& placed,
                                  double scale) const {
    const int p = model_.markers[m].parent;
    double c = options_.child_gap_cost;
    if (p < 0 || !on_trunk_[static_cast<std::size_t>(p)] || static_cast<std::size_t>(p) >= placed.size() ||
        !placed[static_cast<std::size_t>(p)].allFinite())
        return c;
    FramePoint parent = a;
    parent.position = placed[static_cast<std::size_t>(p)];
    double length = 0, tolerance = 1;
    bone(m, a, parent, scale, length, tolerance);
    const double r = ((a.position - parent.position).norm() - length) / (tolerance + options_.placed_tolerance_m);
    return c + std::min(r * r, options_.max_bone_cost);
}

double BodyCheck::unary_cost(std::size_t m, int point, const std::vector<FramePoint>& points,
                             const std::vector<int>& tracker, const std::vector<int>& reference,
                             const std::vector<char>& steady, const std::vector<Eigen::Vector3d>& placed) const {
    if (point < 0) {
        if (tracker[m] < 0) return options_.lost_gap_cost;
        return m < steady.size() && steady[m] ? options_.steady_gap_cost : options_.gap_cost;
    }
    double c = point == tracker[m] ? 0.0 : options_.change_cost;
    const auto placed_at = [&](int k) { return k >= 0 && reference[static_cast<std::size_t>(k)] >= 0; };
    const Eigen::Vector3d x = at(points, point);
    // A trunk marker moves with the body: far from where the body puts it, it is another marker.
    if (on_trunk_[m] && m < placed.size() && placed[m].allFinite()) {
        const double r = std::max(0.0, (x - placed[m]).norm() - options_.placed_tolerance_m) / options_.bone_tolerance_m;
        c += std::min(r * r, options_.max_bone_cost);
    }
    const int a = midline_anchor_[m];
    if (side_[m] != 0 && placed_at(a) && side_[m] * (x - at(points, reference[static_cast<std::size_t>(a)])).dot(lateral_) < -kWrongSide_m)
        c += options_.side_cost;
    const int p = model_.markers[m].parent, g = grandparent_[m];
    if (placed_at(p) && placed_at(g)) {
        const Eigen::Vector3d xg = at(points, reference[static_cast<std::size_t>(g)]);
        if ((xg - x).norm() < (xg - at(points, reference[static_cast<std::size_t>(p)])).norm() - options_.bone_tolerance_m)
            c += options_.order_cost;
    }
    return c;
}

double BodyCheck::cost(const std::vector<FramePoint>& points, const std::vector<int>& labels,
                       const std::vector<int>& tracker, double scale, const std::vector<Eigen::Vector3d>& placed) const {
    double c = 0.0;
    for (std::size_t m = 0; m < model_.markers.size(); ++m) {
        c += unary_cost(m, labels[m], points, tracker, labels, {}, placed);
        const int p = model_.markers[m].parent;
        if (p >= 0 && labels[m] >= 0)
            c += labels[static_cast<std::size_t>(p)] >= 0
                     ? bone_cost(m, points[static_cast<std::size_t>(labels[m])], points[static_cast<std::size_t>(labels[static_cast<std::size_t>(p)])], scale)
                     : gap_parent_cost(m, points[static_cast<std::size_t>(labels[m])], placed, scale);
    }
    return c;
}

void BodyCheck::set_facing(double yaw_rad) {
    lateral_ = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
}

std::vector<int> BodyCheck::check(const std::vector<FramePoint>& points, const std::vector<int>& tracker,
                                  double scale, const std::vector<char>& steady,
                                  const std::vector<Eigen::Vector3d>& placed) const {
    const std::size_t n = model_.markers.size();
    if (tracker.size() != n)
        throw Error("body check: labels for " + std::to_string(tracker.size()) + " markers, the model has " + std::to_string(n));
    if (!options_.enabled) return tracker;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    // Candidates per marker: no point, or any point of its colour.
    std::vector<std::vector<int>> candidates(n);
    for (std::size_t m = 0; m < n; ++m) {
        candidates[m].push_back(-1);
        for (std::size_t p = 0; p < points.size(); ++p)
            if (points[p].colour_class == model_.markers[m].colour_class) candidates[m].push_back(static_cast<int>(p));
    }
    std::vector<int> depth(n, 0), order(n);
    for (std::size_t m = 0; m < n; ++m) {
        order[m] = static_cast<int>(m);
        for (int p = model_.markers[m].parent; p >= 0; p = model_.markers[static_cast<std::size_t>(p)].parent) ++depth[m];
    }
    // Leaves first.
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return depth[static_cast<std::size_t>(a)] > depth[static_cast<std::size_t>(b)]; });

    // The skeleton is a tree, so the labels that minimise the bone costs (edges) plus the
    // per-marker costs (agreeing with the tracker, side, chain order) are found exactly by
    // dynamic programming from the leaves up. Two markers of one colour may then take one
    // point: each way of giving it to one of them (the others barred from it) is solved again,
    // and the best assignment without a shared point wins.
    std::vector<std::vector<double>> subtree(n);  // [m][k]: best cost of m's subtree, m on candidate k
    std::vector<std::vector<int>> choice(n);      // [m][kp]: m's candidate when its parent is on kp
    const auto solve = [&](const std::vector<std::vector<char>>& forbidden, const std::vector<int>& reference,
                           std::vector<int>& labels) {
        for (std::size_t m = 0; m < n; ++m) {
            subtree[m].resize(candidates[m].size());
            for (std::size_t k = 0; k < candidates[m].size(); ++k)
                subtree[m][k] = forbidden[m][k] ? kInf : unary_cost(m, candidates[m][k], points, tracker, reference, steady, placed);
        }
        for (int mi : order) {
            const auto m = static_cast<std::size_t>(mi);
            const int p = model_.markers[m].parent;
            if (p < 0) continue;
            const auto pi = static_cast<std::size_t>(p);
            choice[m].assign(candidates[pi].size(), 0);
            for (std::size_t kp = 0; kp < candidates[pi].size(); ++kp) {
                const int b = candidates[pi][kp];
                double best = kInf;
                for (std::size_t k = 0; k < candidates[m].size(); ++k) {
                    const int a = candidates[m][k];
                    if (a >= 0 && a == b) continue;  // a parent and child of one colour on one point
                    double c = subtree[m][k];
                    if (a >= 0 && b >= 0)
                        c += bone_cost(m, points[static_cast<std::size_t>(a)], points[static_cast<std::size_t>(b)], scale);
                    else if (a >= 0)
                        c += gap_parent_cost(m, points[static_cast<std::size_t>(a)], placed, scale);
                    if (c < best) {
                        best = c;
                        choice[m][kp] = static_cast<int>(k);
                    }
                }
                subtree[pi][kp] += best;
            }
        }
        // Roots take their best candidate; each child the one its parent's choice implies.
        double total = 0.0;
        std::vector<int> pick(n, 0);
        labels.assign(n, -1);
        for (auto it = order.rbegin(); it != order.rend(); ++it) {
            const auto m = static_cast<std::size_t>(*it);
            const int p = model_.markers[m].parent;
            if (p < 0) {
                pick[m] = static_cast<int>(std::min_element(subtree[m].begin(), subtree[m].end()) - subtree[m].begin());
                total += subtree[m][static_cast<std::size_t>(pick[m])];
            } else {
                pick[m] = choice[m][static_cast<std::size_t>(pick[static_cast<std::size_t>(p)])];
            }
            labels[m] = candidates[m][static_cast<std::size_t>(pick[m])];
        }
        return total;
    };
    // Depth-first over the ways of settling shared points, at most max_conflict_solves solves.
    const auto best_without_sharing = [&](const std::vector<int>& reference, double& best_cost) {
        std::vector<int> best_labels = tracker;
        best_cost = kInf;
        int solves = 0;
        std::vector<std::vector<char>> forbidden(n);
        for (std::size_t m = 0; m < n; ++m) forbidden[m].assign(candidates[m].size(), 0);
        const auto search = [&](auto&& self, std::vector<std::vector<char>>& barred) -> void {
            if (solves++ >= options_.max_conflict_solves) return;
            std::vector<int> labels;
            const double c = solve(barred, reference, labels);
            if (!(c < best_cost)) return;  // barring more only costs more
            std::map<int, std::vector<std::size_t>> takers;
            for (std::size_t m = 0; m < n; ++m)
                if (labels[m] >= 0) takers[labels[m]].push_back(m);
            for (const auto& [point, ms] : takers) {
                if (ms.size() < 2) continue;
                for (std::size_t keep : ms) {
                    std::vector<std::vector<char>> next = barred;
                    for (std::size_t m : ms)
                        if (m != keep)
                            for (std::size_t k = 0; k < candidates[m].size(); ++k)
                                if (candidates[m][k] == point) next[m][k] = 1;
                    self(self, next);
                }
                return;
            }
            best_cost = c;
            best_labels = labels;
        };
        search(search, forbidden);
        return best_labels;
    };
    // Side and chain order are judged against the labels' own midline markers and parents:
    // first the tracker's, then once more the first answer's.
    double cost_a = kInf, cost_b = kInf;
    const std::vector<int> first = best_without_sharing(tracker, cost_a);
    if (first == tracker || !(cost_a < kInf)) return cost_a < kInf ? first : tracker;
    const std::vector<int> second = best_without_sharing(first, cost_b);
    return cost_b < kInf ? second : first;
}

void BodyCheck::learn(const std::vector<FramePoint>& points, const std::vector<int>& labels, double scale) {
    // Facing from the trunk alone: swinging limbs say nothing about where the body faces.
    Eigen::Vector3d left = Eigen::Vector3d::Zero();
    for (std::size_t m = 0; m < model_.markers.size(); ++m) {
        const int a = midline_anchor_[m];
        if (side_[m] == 0 || a != model_.markers[m].parent || labels[m] < 0 || labels[static_cast<std::size_t>(a)] < 0) continue;
        left += side_[m] * (at(points, labels[m]) - at(points, labels[static_cast<std::size_t>(a)]));
    }
    left.y() = 0;
    if (left.norm() > 0.05) lateral_ = left.normalized();
    for (std::size_t m = 0; m < model_.markers.size(); ++m) {
        const int p = model_.markers[m].parent;
        if (p < 0 || labels[m] < 0 || labels[static_cast<std::size_t>(p)] < 0) continue;
        const FramePoint& a = points[static_cast<std::size_t>(labels[m])];
        const FramePoint& b = points[static_cast<std::size_t>(labels[static_cast<std::size_t>(p)])];
        double length = 0, tolerance = 1;
        bone(m, a, b, scale, length, tolerance);
        const double d = (a.position - b.position).norm();
        if (std::abs(d - length) > 2 * tolerance) continue;
        BoneLength& l = learnt_[m];
        ++l.frames;
        const double delta = d - l.mean;
        l.mean += delta / l.frames;
        l.m2 += delta * (d - l.mean);
    }
}

}  // namespace huecap
