#include "huecap/solve/posed_joints.hpp"

namespace huecap {

void report_posed_joints(const Skeleton& skeleton, const JointTargets& targets,
                         const std::vector<std::pair<std::string, std::string>>& undefined,
                         const std::string& marker_set, FitReport& r) {
    const int n = skeleton.joint_count();
    std::vector<char> below(n, 0);  // a targeted joint in the subtree, itself included
    for (int j = n - 1; j >= 0; --j) {
        if (targets.targeted(j)) below[j] = 1;
        const int p = skeleton.joints[j].parent;
        if (p >= 0 && below[j]) below[p] = 1;
    }
    r.posed_joints.clear(), r.placed_joints.clear(), r.rest_joints.clear();
    for (int j = 0; j < n; ++j) {
        const std::string& name = skeleton.joints[j].name;
        if (targets.targeted(j)) r.posed_joints.push_back(name);
        else if (below[j]) r.placed_joints.push_back(name);
        else r.rest_joints.push_back(name);
    }
    r.undefined_joints = undefined;
    if (undefined.empty() && r.rest_joints.empty()) return;
    std::string w;
    if (!undefined.empty()) {
        w = "marker set " + marker_set + " cannot define";
        for (std::size_t i = 0; i < undefined.size(); ++i)
            w += (i ? "; " : " ") + undefined[i].first + " (" + undefined[i].second + ")";
        w += ": solved from the joints that are defined";
    }
    if (!r.rest_joints.empty()) {
        w += std::string(w.empty() ? "" : "; ") + "not posed (left at the template's rest pose):";
        for (const auto& j : r.rest_joints) w += " " + j;
    }
    r.warnings.push_back(w);
}

}  // namespace huecap
