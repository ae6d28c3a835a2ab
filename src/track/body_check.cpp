#include "huecap/track/body_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <map>

#include "huecap/error.hpp"

namespace huecap {

namespace {

// A marker hangs off the trunk when its parent sits on the body's midline
// (TrackerMarker::on_midline) and it sits clearly (this far) to one side.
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
    children_.resize(n);
    std::vector<int> depth(n, 0);
    for (std::size_t m = 0; m < n; ++m) {
        order_.push_back(static_cast<int>(m));
        if (model_.markers[m].parent >= 0) children_[static_cast<std::size_t>(model_.markers[m].parent)].push_back(static_cast<int>(m));
        for (int p = model_.markers[m].parent; p >= 0; p = model_.markers[static_cast<std::size_t>(p)].parent) ++depth[m];
    }
    // Leaves first.
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return depth[static_cast<std::size_t>(a)] > depth[static_cast<std::size_t>(b)]; });
    // The trunk: midline markers and the markers hanging off them (shoulders, hips), where the
    // rest pose placed on the body puts them within a few centimetres in any pose.
    on_trunk_.assign(n, 0);
    for (std::size_t m = 0; m < n; ++m) {
        const int p = model_.markers[m].parent;
        const auto midline = [&](int k) { return model_.markers[static_cast<std::size_t>(k)].on_midline(); };
        on_trunk_[m] = midline(static_cast<int>(m)) || (p >= 0 && midline(p));
    }
    // Markers within two bones of a midline marker (shoulders, elbows, hips, knees) keep to their
    // side of it; the ends of the limbs (wrists, ankles) may cross over.
    for (std::size_t m = 0; m < n; ++m) {
        int anchor = model_.markers[m].parent;
        if (anchor >= 0 && !model_.markers[static_cast<std::size_t>(anchor)].on_midline())
            anchor = model_.markers[static_cast<std::size_t>(anchor)].parent;
        if (anchor < 0 || !model_.markers[static_cast<std::size_t>(anchor)].on_midline()) continue;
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

double BodyCheck::bone_cost(std::size_t m, const FramePoint& a, const FramePoint& b, double scale,
                            double extra_tolerance) const {
    double length = 0, tolerance = 1;
    bone(m, a, b, scale, length, tolerance);
    const double r = ((a.position - b.position).norm() - length) / (tolerance + extra_tolerance);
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
    return c + bone_cost(m, a, parent, scale, options_.placed_tolerance_m);
}

double BodyCheck::unary_cost(std::size_t m, int point, const std::vector<FramePoint>& points,
                             const std::vector<int>& tracker, const std::vector<char>& steady,
                             const std::vector<Eigen::Vector3d>& placed) const {
    if (point < 0) {
        if (tracker[m] < 0) return options_.lost_gap_cost;
        return m < steady.size() && steady[m] ? options_.steady_gap_cost : options_.gap_cost;
    }
    double c = point == tracker[m] ? 0.0 : options_.change_cost;
    // A trunk marker moves with the body: far from where the body puts it, it is another marker.
    if (on_trunk_[m] && m < placed.size() && placed[m].allFinite()) {
        const double r = std::max(0.0, (at(points, point) - placed[m]).norm() - options_.placed_tolerance_m) / options_.bone_tolerance_m;
        c += std::min(r * r, options_.max_bone_cost);
    }
    return c;
}

bool BodyCheck::stand_in(std::size_t k, int point, const std::vector<FramePoint>& points,
                         const std::vector<Eigen::Vector3d>& placed, Eigen::Vector3d& x) const {
    if (point >= 0) {
        x = at(points, point);
        return true;
    }
    if (!on_trunk_[k] || k >= placed.size() || !placed[k].allFinite()) return false;
    x = placed[k];
    return true;
}

double BodyCheck::side_cost(std::size_t m, const Eigen::Vector3d& x, const Eigen::Vector3d& anchor) const {
    return side_[m] * (x - anchor).dot(lateral_) < -kWrongSide_m ? options_.side_cost : 0.0;
}

double BodyCheck::edge_cost(std::size_t m, int point, int parent_point, const std::vector<FramePoint>& points,
                            const std::vector<Eigen::Vector3d>& placed, double scale) const {
    if (point < 0) return 0.0;
    const auto p = static_cast<std::size_t>(model_.markers[m].parent);
    double c = parent_point >= 0 ? bone_cost(m, points[static_cast<std::size_t>(point)], points[static_cast<std::size_t>(parent_point)], scale)
                                 : gap_parent_cost(m, points[static_cast<std::size_t>(point)], placed, scale);
    Eigen::Vector3d xp;
    if (side_[m] != 0 && midline_anchor_[m] == static_cast<int>(p) && stand_in(p, parent_point, points, placed, xp))
        c += side_cost(m, at(points, point), xp);
    return c;
}

double BodyCheck::chain_cost(std::size_t m, int point, int parent_point, int grandparent_point,
                             const std::vector<FramePoint>& points, const std::vector<Eigen::Vector3d>& placed) const {
    const int g = grandparent_[m];
    if (point < 0 || g < 0) return 0.0;
    const auto p = static_cast<std::size_t>(model_.markers[m].parent);
    Eigen::Vector3d xg, xp;
    if (!stand_in(static_cast<std::size_t>(g), grandparent_point, points, placed, xg)) return 0.0;
    const Eigen::Vector3d x = at(points, point);
    double c = 0.0;
    if (side_[m] != 0 && midline_anchor_[m] == g) c += side_cost(m, x, xg);
    // The end of a chain is farther from its start than the middle is (the wrist from the
    // shoulder than the elbow, the head from the chest than the neck), whatever the actor's
    // proportions: the one thing that tells three markers of one colour along a limb apart
    // when their bones are about as long.
    if (stand_in(p, parent_point, points, placed, xp)) {
        // A limb bends at its middle joint (an elbow, a knee); the trunk's chains barely bend.
        const double middle = (xp - xg).norm();
        const double bend = model_.markers[p].on_midline() ? 0.0 : options_.order_fraction * middle;
        const double r = std::max(0.0, middle - (x - xg).norm()) / (options_.order_tolerance_m + bend);
        c += options_.order_cost * std::min(r * r, options_.max_bone_cost);
    }
    return c;
}

double BodyCheck::cost(const std::vector<FramePoint>& points, const std::vector<int>& labels,
                       const std::vector<int>& tracker, double scale, const std::vector<Eigen::Vector3d>& placed) const {
    const auto label_of = [&](int k) { return k >= 0 ? labels[static_cast<std::size_t>(k)] : -1; };
    double c = 0.0;
    for (std::size_t m = 0; m < model_.markers.size(); ++m) {
        c += unary_cost(m, labels[m], points, tracker, {}, placed);
        const int p = model_.markers[m].parent;
        if (p < 0) continue;
        c += edge_cost(m, labels[m], label_of(p), points, placed, scale) +
             chain_cost(m, labels[m], label_of(p), label_of(grandparent_[m]), points, placed);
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
    const auto parent_count = [&](std::size_t m) {
        const int p = model_.markers[m].parent;
        return p >= 0 ? candidates[static_cast<std::size_t>(p)].size() : std::size_t{1};
    };
    const auto candidate_of = [&](int k, std::size_t i) { return k >= 0 ? candidates[static_cast<std::size_t>(k)][i] : -1; };

    // The skeleton is a tree, and every cost joins a marker to at most its parent and
    // grandparent (bones, side of the midline, order along the chain), so the labels of least
    // cost are found exactly by dynamic programming from the leaves up over the pair (marker's
    // point, parent's point). Two markers of one colour that are neither parent nor grandparent
    // of each other may then take one point: each way of giving it to one of them (the others
    // barred from it) is solved again, and the best assignment without a shared point wins.
    std::vector<std::vector<double>> subtree(n);  // [m][k * |K_parent| + kp]: m on k, its parent on kp
    std::vector<std::vector<int>> choice(n);      // [c][k * |K_grandparent| + kg]: c's candidate, its parent on k
    const auto solve = [&](const std::vector<std::vector<char>>& forbidden, std::vector<int>& labels) {
        for (int mi : order_) {
            const auto m = static_cast<std::size_t>(mi);
            const int p = model_.markers[m].parent;
            const std::size_t km_count = candidates[m].size(), kp_count = parent_count(m);
            subtree[m].assign(km_count * kp_count, kInf);
            for (const int c : children_[m]) choice[static_cast<std::size_t>(c)].assign(km_count * kp_count, 0);
            for (std::size_t k = 0; k < km_count; ++k) {
                if (forbidden[m][k]) continue;
                const int a = candidates[m][k];
                const double own = unary_cost(m, a, points, tracker, steady, placed);
                for (std::size_t kp = 0; kp < kp_count; ++kp) {
                    const int b = candidate_of(p, kp);
                    if (a >= 0 && a == b) continue;  // a parent and child of one colour on one point
                    double total = own + (p >= 0 ? edge_cost(m, a, b, points, placed, scale) : 0.0);
                    for (const int ci : children_[m]) {
                        const auto c = static_cast<std::size_t>(ci);
                        double best = kInf;
                        int best_kc = 0;
                        for (std::size_t kc = 0; kc < candidates[c].size(); ++kc) {
                            const int x = candidates[c][kc];
                            if (x >= 0 && (x == a || x == b)) continue;
                            const double v = subtree[c][kc * km_count + k] + chain_cost(c, x, a, b, points, placed);
                            if (v < best) {
                                best = v;
                                best_kc = static_cast<int>(kc);
                            }
                        }
                        total += best;
                        choice[c][k * kp_count + kp] = best_kc;
                    }
                    subtree[m][k * kp_count + kp] = total;
                }
            }
        }
        // Roots take their best candidate; each child the one its parent's and grandparent's imply.
        double total = 0.0;
        std::vector<std::size_t> pick(n, 0);
        labels.assign(n, -1);
        for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
            const auto m = static_cast<std::size_t>(*it);
            const int p = model_.markers[m].parent;
            if (p < 0) {
                pick[m] = static_cast<std::size_t>(std::min_element(subtree[m].begin(), subtree[m].end()) - subtree[m].begin());
                total += subtree[m][pick[m]];
            } else {
                const auto pi = static_cast<std::size_t>(p);
                const int g = model_.markers[pi].parent;
                const std::size_t kg = g >= 0 ? pick[static_cast<std::size_t>(g)] : 0;
                pick[m] = static_cast<std::size_t>(choice[m][pick[pi] * parent_count(pi) + kg]);
            }
            labels[m] = candidates[m][pick[m]];
        }
        return total;
    };
    // Depth-first over the ways of settling shared points, at most max_conflict_solves solves.
    std::vector<int> best_labels = tracker;
    double best_cost = kInf;
    int solves = 0;
    std::vector<std::vector<char>> forbidden(n);
    for (std::size_t m = 0; m < n; ++m) forbidden[m].assign(candidates[m].size(), 0);
    const auto search = [&](auto&& self, std::vector<std::vector<char>>& barred) -> void {
        if (solves++ >= options_.max_conflict_solves) return;
        std::vector<int> labels;
        const double c = solve(barred, labels);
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
