#include "huecap/stereo/link.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "huecap/stereo/assignment.hpp"

namespace huecap {

namespace {

bool passes(const LinkOptions& o, double row_mismatch, double disparity) {
    return std::abs(row_mismatch) <= o.row_tolerance_px && disparity >= o.min_disparity_px &&
           disparity <= o.max_disparity_px;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// Blobs of one frame after rectification, grouped by colour class.
class LinkProblem {
public:
    LinkProblem(const StereoRig& rig, const std::vector<Blob>& left, const std::vector<Blob>& right,
                const LinkOptions& options)
        : rig_(rig), options_(options) {
        for (const Blob& b : left) left_.push_back(rig.rectify(StereoSide::left, b.centre));
        for (const Blob& b : right) right_.push_back(rig.rectify(StereoSide::right, b.centre));
        for (std::size_t i = 0; i < left.size(); ++i)
            if (left[i].colour_class >= 0) classes_[left[i].colour_class].first.push_back(static_cast<int>(i));
        for (std::size_t j = 0; j < right.size(); ++j)
            if (right[j].colour_class >= 0) classes_[right[j].colour_class].second.push_back(static_cast<int>(j));
    }

    using Sides = std::pair<std::vector<int>, std::vector<int>>;
    const std::map<int, Sides>& classes() const { return classes_; }

    double disparity(int i, int j) const { return rig_.disparity_sign() * (l(i).x() - r(j).x()); }
    double row(int i, int j) const { return l(i).y() - r(j).y(); }
    bool allowed(int i, int j) const { return passes(options_, row(i, j), disparity(i, j)); }
    const Eigen::Vector2d& l(int i) const { return left_[static_cast<std::size_t>(i)]; }
    const Eigen::Vector2d& r(int j) const { return right_[static_cast<std::size_t>(j)]; }

    // Minimum-cost one-to-one pairs of one class. With a typical disparity, a match is also
    // scored by its distance from it; leaving a blob unpaired costs more than any gated pair,
    // so the result has as many matches as the gates allow.
    std::vector<std::pair<int, int>> optimal(const Sides& s, double typical) const {
        const std::vector<int>&ls = s.first, &rs = s.second;
        const double spread = std::max(options_.disparity_spread * typical, 1.0);
        Eigen::MatrixXd cost(static_cast<Eigen::Index>(ls.size()), static_cast<Eigen::Index>(rs.size()));
        for (std::size_t a = 0; a < ls.size(); ++a)
            for (std::size_t b = 0; b < rs.size(); ++b) {
                const int i = ls[a], j = rs[b];
                const double row_term = row(i, j) / options_.row_tolerance_px;
                const double disp_term = typical > 0 ? (disparity(i, j) - typical) / spread : 0.0;
                cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
                    allowed(i, j) ? row_term * row_term + disp_term * disp_term : kForbidden;
            }
        const std::vector<int> match = assign_min_cost(cost, 1e6);
        std::vector<std::pair<int, int>> pairs;
        for (std::size_t a = 0; a < ls.size(); ++a)
            if (match[a] >= 0) pairs.emplace_back(ls[a], rs[static_cast<std::size_t>(match[a])]);
        return pairs;
    }

    // The paper's: each left blob in turn takes the nearest free right blob that passes.
    std::vector<std::pair<int, int>> greedy(const Sides& s) const {
        std::vector<std::pair<int, int>> pairs;
        std::vector<char> taken(s.second.size(), 0);
        for (int i : s.first) {
            int best = -1;
            double best_distance = std::numeric_limits<double>::infinity();
            for (std::size_t b = 0; b < s.second.size(); ++b) {
                const int j = s.second[b];
                if (taken[b] || !allowed(i, j)) continue;
                const double dist = (l(i) - r(j)).norm();
                if (dist < best_distance) {
                    best_distance = dist;
                    best = static_cast<int>(b);
                }
            }
            if (best >= 0) {
                taken[static_cast<std::size_t>(best)] = 1;
                pairs.emplace_back(i, s.second[static_cast<std::size_t>(best)]);
            }
        }
        return pairs;
    }

private:
    const StereoRig& rig_;
    const LinkOptions& options_;
    std::vector<Eigen::Vector2d> left_, right_;
    std::map<int, Sides> classes_;
};

}  // namespace

std::vector<StereoLink> link_blobs(const StereoRig& rig, const std::vector<Blob>& left,
                                   const std::vector<Blob>& right, const LinkOptions& options) {
    const LinkProblem problem(rig, left, right, options);
    std::map<int, std::vector<std::pair<int, int>>> pairs;
    if (options.method == LinkMethod::optimal) {
        // Pass 1 by rows alone; its median disparity (robust: most classes are unambiguous)
        // is the frame's typical disparity for pass 2.
        std::vector<double> disparities;
        for (const auto& [cls, sides] : problem.classes())
            for (const auto& [i, j] : problem.optimal(sides, 0.0)) disparities.push_back(problem.disparity(i, j));
        const double typical = median(disparities);
        for (const auto& [cls, sides] : problem.classes()) pairs[cls] = problem.optimal(sides, typical);
    } else {
        for (const auto& [cls, sides] : problem.classes()) pairs[cls] = problem.greedy(sides);
    }
    std::vector<StereoLink> links;
    for (const auto& [cls, class_pairs] : pairs)
        for (const auto& [i, j] : class_pairs) {
            StereoLink link;
            link.left = i;
            link.right = j;
            link.colour_class = cls;
            link.point = triangulate_rectified(rig, problem.l(i), problem.r(j));
            links.push_back(link);
        }
    std::sort(links.begin(), links.end(), [](const StereoLink& a, const StereoLink& b) {
        return a.colour_class != b.colour_class ? a.colour_class < b.colour_class : a.left < b.left;
    });
    return links;
}

}  // namespace huecap
