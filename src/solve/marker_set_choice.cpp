#include "huecap/solve/marker_set_choice.hpp"

#include <algorithm>

#include "huecap/error.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

std::vector<MarkerSetFit> rank_shipped_marker_sets(const std::vector<std::string>& labels) {
    std::vector<MarkerSetFit> out;
    for (const auto& name : shipped_marker_sets()) {
        const MarkerSet set = find_marker_set(name);
        if (set.default_skeleton.empty()) continue;
        const SkeletonTemplate skeleton = find_skeleton_template(set.default_skeleton);
        MarkerSetFit fit;
        fit.name = name;
        fit.joints_total = static_cast<int>(set.joints.size());
        fit.markers_total = static_cast<int>(set.markers.size());
        try {
            const MarkerBinding b = bind_marker_set(set, skeleton.skeleton, labels);
            fit.joints_defined = static_cast<int>(b.terms.size());
            fit.markers_found = static_cast<int>(b.name_mapping.size());
        } catch (const Error&) {
            continue;  // defines no joint from these labels
        }
        out.push_back(fit);
    }
    std::stable_sort(out.begin(), out.end(), [](const MarkerSetFit& a, const MarkerSetFit& b) {
        if (a.joints_defined != b.joints_defined) return a.joints_defined > b.joints_defined;
        return static_cast<double>(a.markers_found) / a.markers_total > static_cast<double>(b.markers_found) / b.markers_total;
    });
    return out;
}

std::optional<MarkerSetFit> choose_marker_set(const std::vector<std::string>& labels, int min_joints) {
    const auto ranked = rank_shipped_marker_sets(labels);
    if (ranked.empty() || ranked.front().joints_defined < min_joints) return std::nullopt;
    return ranked.front();
}

}  // namespace huecap
