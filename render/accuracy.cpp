#include "huecap/render/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"
#include "huecap/solve/bend_angles.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap::render {

MarkerAccuracy compare_markers(const MarkerSequence& captured, const MarkerSequence& truth) {
    MarkerAccuracy a;
    std::vector<int> column(truth.marker_count(), -1);
    bool any = false;
    for (int m = 0; m < truth.marker_count(); ++m) {
        column[m] = captured.find(truth.names[m]);
        any = any || column[m] >= 0;
    }
    if (!any) throw Error("accuracy: the capture names none of the truth markers");
    const int frames = std::min(captured.frame_count(), truth.frame_count());
    std::vector<double> sum(truth.marker_count(), 0.0);
    std::vector<long> count(truth.marker_count(), 0);
    double total = 0.0;
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < truth.marker_count(); ++m) {
            if (truth.is_missing(f, m)) continue;
            ++a.truth_samples;
            if (column[m] < 0 || captured.is_missing(f, column[m])) continue;
            const Eigen::Vector3f c = captured.at(f, column[m]);
            const double e = (c - truth.at(f, m)).cast<double>().norm();
            total += e * e;
            sum[m] += e * e;
            ++count[m];
            ++a.samples;
            a.max_mm = std::max(a.max_mm, 1000 * e);
            for (int k = 0; k < truth.marker_count(); ++k)
                if (k != m && !truth.is_missing(f, k) && (c - truth.at(f, k)).cast<double>().norm() < e) {
                    ++a.mislabelled;
                    break;
                }
        }
    a.rms_mm = a.samples ? 1000 * std::sqrt(total / a.samples) : std::numeric_limits<double>::quiet_NaN();
    for (int m = 0; m < truth.marker_count(); ++m)
        a.rms_mm_per_marker.push_back(count[m] ? 1000 * std::sqrt(sum[m] / count[m]) : std::numeric_limits<double>::quiet_NaN());
    return a;
}

MotionAccuracy compare_motions(const Clip& solved, const Clip& truth, const std::vector<std::string>& joints) {
    MotionAccuracy a;
    std::vector<std::pair<int, int>> pairs;
    for (int j = 0; j < truth.joint_count(); ++j) {
        const std::string& name = truth.skeleton.joints[j].name;
        if (!joints.empty() && std::find(joints.begin(), joints.end(), name) == joints.end()) continue;
        const int s = solved.skeleton.find(name);
        if (s >= 0) pairs.emplace_back(s, j);
    }
    if (pairs.empty()) throw Error("accuracy: the solved and true skeletons share no joint names");
    a.frames = std::min(solved.frame_count(), truth.frame_count());
    double sum = 0;
    long n = 0;
    for (int f = 0; f < a.frames; ++f) {
        const auto ps = world_positions(solved, f), pt = world_positions(truth, f);
        for (auto [s, t] : pairs) {
            sum += (ps[s] - pt[t]).squaredNorm();
            ++n;
        }
    }
    a.joint_rms_mm = n ? 1000 * std::sqrt(sum / n) : 0.0;
    const BendAngles as = compute_bend_angles(solved, template_from_skeleton(solved.skeleton, "solved").roles);
    const BendAngles at = compute_bend_angles(truth, template_from_skeleton(truth.skeleton, "truth").roles);
    auto rms = [&](const char* l, const char* r) {
        double s2 = 0;
        long k = 0;
        for (const char* name : {l, r}) {
            const int i = as.find(name), j = at.find(name);
            if (i < 0 || j < 0) continue;
            for (int f = 0; f < a.frames; ++f) {
                const double d = as.at(f, i) - at.at(f, j);
                if (std::isfinite(d)) {
                    s2 += d * d;
                    ++k;
                }
            }
        }
        return k ? std::sqrt(s2 / k) : std::numeric_limits<double>::quiet_NaN();
    };
    a.knee_rms_deg = rms("l_knee_flexion", "r_knee_flexion");
    a.elbow_rms_deg = rms("l_elbow_flexion", "r_elbow_flexion");
    return a;
}

}  // namespace huecap::render
