#include "huecap/solve/segment_shapes.hpp"

#include <algorithm>

#include "huecap/solve/rigid_segments.hpp"

namespace huecap {

namespace {

double median(std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

}  // namespace

int fit_segment_shapes(Skeleton& skeleton, const JointTargets& targets, const SegmentShapeOptions& options) {
    const int n = skeleton.joint_count();
    const double tiny = 1e-9 * std::max(1.0, skeleton.rest_height());
    const bool has_bridged = targets.bridged.size() == targets.positions.size();
    auto measured = [&](int f, int j) {
        return targets.has(f, j) && !(has_bridged && targets.bridged[static_cast<std::size_t>(f) * targets.joints + j]);
    };
    int refitted = 0;
    const std::vector<Eigen::Vector3d> rest = skeleton.rest_positions();
    for (int k = 0; k < n; ++k) {
        std::vector<int> children;
        for (int c : skeleton.children(k))
            if (targets.targeted(c) && skeleton.joints[c].offset.norm() > tiny) children.push_back(c);
        if (children.size() < 2) continue;
        std::vector<int> points = children;  // the segment's targeted joints, the parent last when targeted
        const bool parent_targeted = targets.targeted(k);
        if (parent_targeted) points.push_back(k);
        if (points.size() < 3) continue;
        std::vector<int> frames;
        for (int f = 0; f < targets.frames; ++f)
            if (std::all_of(points.begin(), points.end(), [&](int j) { return measured(f, j); })) frames.push_back(f);
        if (static_cast<int>(frames.size()) < options.min_frames) continue;

        // Generalised Procrustes: every frame's points fitted onto the current mean shape, the
        // mean shape the per-coordinate median of the fitted points.
        const std::size_t m = points.size();
        std::vector<Eigen::Vector3d> shape(m), seen(m);
        for (std::size_t i = 0; i < m; ++i) shape[i] = targets.at(frames.front(), points[i]);
        std::vector<std::vector<Eigen::Vector3d>> fitted(frames.size(), std::vector<Eigen::Vector3d>(m));
        std::vector<double> coordinate(frames.size());
        for (int round = 0; round < options.iterations; ++round) {
            for (std::size_t s = 0; s < frames.size(); ++s) {
                for (std::size_t i = 0; i < m; ++i) seen[i] = targets.at(frames[s], points[i]);
                const Eigen::Isometry3d T = rigid_fit(seen, shape);
                for (std::size_t i = 0; i < m; ++i) fitted[s][i] = T * seen[i];
            }
            for (std::size_t i = 0; i < m; ++i)
                for (int axis = 0; axis < 3; ++axis) {
                    for (std::size_t s = 0; s < frames.size(); ++s) coordinate[s] = fitted[s][i][axis];
                    shape[i][axis] = median(coordinate);
                }
        }
        // Into the rest pose: the template's points fitted onto the shape, the shape brought back.
        std::vector<Eigen::Vector3d> template_points(m);
        for (std::size_t i = 0; i < m; ++i) template_points[i] = rest[static_cast<std::size_t>(points[i])];
        const Eigen::Isometry3d to_shape = rigid_fit(template_points, shape);
        const Eigen::Isometry3d to_rest = to_shape.inverse();
        const Eigen::Vector3d origin = parent_targeted ? Eigen::Vector3d(to_rest * shape.back()) : rest[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < children.size(); ++i) {
            Joint& child = skeleton.joints[static_cast<std::size_t>(children[i])];
            const Eigen::Vector3d offset = to_rest * shape[i] - origin;
            // The child's own subtree moves with it: its offsets are relative, nothing else changes.
            child.offset = offset;
        }
        ++refitted;
    }
    return refitted;
}

}  // namespace huecap
