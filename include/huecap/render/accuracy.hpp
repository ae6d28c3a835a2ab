#pragma once
// How close a capture and a solve came to the ground truth of a synthetic take: the figures of
// `huecap demo`'s accuracy table and of the end-to-end tests.
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"

namespace huecap::render {

struct MarkerAccuracy {
    long samples = 0;          // captured samples compared (both present)
    long truth_samples = 0;    // truth samples in the compared frames
    double rms_mm = 0.0, max_mm = 0.0;
    long mislabelled = 0;      // samples nearer another truth marker than their own
    std::vector<double> rms_mm_per_marker;  // in truth order, NaN when never captured
};

// Frames are matched by index, markers by name. Throws Error when no name matches.
MarkerAccuracy compare_markers(const MarkerSequence& captured, const MarkerSequence& truth);

struct MotionAccuracy {
    double joint_rms_mm = 0.0;  // over the joints both clips name (and `joints`, when given)
    double knee_rms_deg = 0.0;  // flexion, both knees
    double elbow_rms_deg = 0.0;
    int frames = 0;
};

// Frames matched by index. `joints`: names to compare, empty for all shared names.
MotionAccuracy compare_motions(const Clip& solved, const Clip& truth, const std::vector<std::string>& joints = {});

// The paper's eq. 11: depth change for one pixel of disparity at depth z, K = f_px b.
inline double depth_resolution_m(double disparity_constant_px_m, double depth_m) {
    return depth_m * depth_m / (disparity_constant_px_m + depth_m);
}

}  // namespace huecap::render
