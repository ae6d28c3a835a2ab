#pragma once
// Gaps in joint targets: runs of frames where a joint's markers are missing. Short gaps inside the
// take are bridged by cubic Hermite interpolation (slopes from the samples either side); longer
// ones, and gaps at the start or end of the take, stay missing: that joint then drops out of
// those frames' cost, and the gap is reported.
#include <vector>

#include "huecap/solve/joint_targets.hpp"

namespace huecap {

struct TargetGap {
    int joint = -1;
    int first = 0;  // first missing frame (0-based index into the take)
    int last = 0;   // last missing frame
    bool filled = false;
    int length() const { return last - first + 1; }
};

// Fills gaps of at most `max_gap_frames` frames in place and returns every gap of every
// targeted joint (filled or not), in joint then frame order.
std::vector<TargetGap> fill_target_gaps(JointTargets& targets, int max_gap_frames);

}  // namespace huecap
