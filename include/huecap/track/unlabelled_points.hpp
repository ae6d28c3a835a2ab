#pragma once
// Triangulated points the labeller could not place, kept as Vicon and Qualisys keep them:
// unlabelled trajectories named *1, *2, ... A point joins the trajectory whose last point (in
// the previous frame) is nearest, within `join_m`; else it starts a new one. Nothing the
// cameras saw is thrown away, and `huecap solve` ignores these columns (is_unlabelled).
#include <Eigen/Core>
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/track/tracker_model.hpp"

namespace huecap {

class UnlabelledPoints {
public:
    explicit UnlabelledPoints(double join_m = 0.15) : join_m_(join_m) {}

    // One frame's unlabelled points (any order); frames are counted from the first call.
    void add_frame(const std::vector<FramePoint>& points);

    int frames() const { return frames_; }
    int trajectories() const { return static_cast<int>(columns_.size()); }
    long samples() const { return samples_; }
    // Trajectory t at frame f (NaN where it has no point).
    Eigen::Vector3f at(int frame, int trajectory) const;
    // Appends the trajectories to `sequence` as columns *1, *2, ..., numbered on after the
    // unlabelled columns it already has (sequence.frame_count() must equal frames()); residuals
    // the points' detector confidence.
    void append_to(MarkerSequence& sequence) const;

private:
    double join_m_;
    int frames_ = 0;
    long samples_ = 0;
    std::vector<std::vector<Eigen::Vector3f>> columns_;  // per trajectory, per frame
    std::vector<std::vector<float>> confidence_;         // per trajectory, per frame
};

}  // namespace huecap
