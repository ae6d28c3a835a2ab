#include "huecap/track/unlabelled_points.hpp"

#include <algorithm>

#include "huecap/error.hpp"
#include "huecap/stereo/assignment.hpp"

namespace huecap {

void UnlabelledPoints::add_frame(const std::vector<FramePoint>& points) {
    const std::size_t t = columns_.size();
    // Trajectories that had a point in the last frame take this frame's nearest points.
    std::vector<int> live;
    for (std::size_t c = 0; c < t; ++c)
        if (frames_ > 0 && columns_[c][static_cast<std::size_t>(frames_ - 1)].allFinite()) live.push_back(static_cast<int>(c));
    std::vector<int> column_of(points.size(), -1);
    if (!live.empty() && !points.empty()) {
        Eigen::MatrixXd cost(static_cast<Eigen::Index>(live.size()), static_cast<Eigen::Index>(points.size()));
        for (std::size_t a = 0; a < live.size(); ++a)
            for (std::size_t b = 0; b < points.size(); ++b) {
                const Eigen::Vector3f last = columns_[static_cast<std::size_t>(live[a])][static_cast<std::size_t>(frames_ - 1)];
                const double d = (points[b].position - last.cast<double>()).norm();
                cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = d <= join_m_ ? d : kForbidden;
            }
        const std::vector<int> match = assign_min_cost(cost, join_m_);
        for (std::size_t a = 0; a < live.size(); ++a)
            if (match[a] >= 0) column_of[static_cast<std::size_t>(match[a])] = live[a];
    }
    for (auto& column : columns_) column.push_back(missing_position());
    for (auto& column : confidence_) column.push_back(kMissing);
    for (std::size_t p = 0; p < points.size(); ++p) {
        if (!points[p].position.allFinite()) continue;
        if (column_of[p] < 0) {
            column_of[p] = static_cast<int>(columns_.size());
            columns_.emplace_back(static_cast<std::size_t>(frames_ + 1), missing_position());
            confidence_.emplace_back(static_cast<std::size_t>(frames_ + 1), kMissing);
        }
        const auto c = static_cast<std::size_t>(column_of[p]);
        columns_[c].back() = points[p].position.cast<float>();
        confidence_[c].back() = static_cast<float>(std::clamp(points[p].confidence, 1e-3, 1.0));
        ++samples_;
    }
    ++frames_;
}

Eigen::Vector3f UnlabelledPoints::at(int frame, int trajectory) const {
    return columns_.at(static_cast<std::size_t>(trajectory)).at(static_cast<std::size_t>(frame));
}

void UnlabelledPoints::append_to(MarkerSequence& sequence) const {
    if (sequence.frame_count() != frames_)
        throw Error("unlabelled points: " + std::to_string(frames_) + " frames, the sequence has " +
                    std::to_string(sequence.frame_count()));
    if (columns_.empty()) return;
    const int old_markers = sequence.marker_count();
    const int markers = old_markers + static_cast<int>(columns_.size());
    std::vector<Eigen::Vector3f> positions;
    std::vector<float> residuals;
    positions.reserve(static_cast<std::size_t>(markers) * static_cast<std::size_t>(frames_));
    const bool had_residuals = sequence.residuals.size() == sequence.positions.size();
    for (int f = 0; f < frames_; ++f) {
        for (int m = 0; m < old_markers; ++m) {
            positions.push_back(sequence.at(f, m));
            residuals.push_back(had_residuals ? sequence.residuals[static_cast<std::size_t>(f * old_markers + m)] : kMissing);
        }
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            positions.push_back(columns_[c][static_cast<std::size_t>(f)]);
            residuals.push_back(confidence_[c][static_cast<std::size_t>(f)]);
        }
    }
    const std::size_t before = static_cast<std::size_t>(
        std::count_if(sequence.names.begin(), sequence.names.end(), [](const std::string& n) { return !n.empty() && n[0] == '*'; }));
    for (std::size_t c = 0; c < columns_.size(); ++c) sequence.names.push_back("*" + std::to_string(before + c + 1));
    sequence.positions = std::move(positions);
    sequence.residuals = std::move(residuals);
}

}  // namespace huecap
