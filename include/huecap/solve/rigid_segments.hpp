#pragma once
// Rigid segments from the markers' own motion (Kirk, O'Brien and Forsyth, CVPR 2005): markers on
// one body segment keep their mutual distances through a take, markers across a joint do not.
// Markers are grouped by average-linkage clustering on the standard deviation of their distances
// over the take (a pair's "spread"), merging while the mean spread between two groups stays under
// max_spread (8 mm: skin and soft tissue move markers a few millimetres against each other, a
// joint that bends by a few degrees moves them more); groups of fewer than three markers span no
// frame and are left unused. In a clean take the grouping stops earlier, at the first merge whose
// spread jumps to strong_gap times the one before (noise, then a joint). A joint that never moves in the take leaves its two segments one.
// Each segment's pose per frame is the rigid fit (Kabsch) of its mean shape to the markers seen.
#include <Eigen/Geometry>
#include <vector>

#include "huecap/marker_sequence.hpp"

namespace huecap {

struct RigidSegmentOptions {
    int max_frames = 600;             // frames sampled (evenly) for the statistics
    double max_spread_m = 0.008;      // groups whose markers' mean spread exceeds this stay apart
    double strong_gap = 2.5;          // a merge this many times the spread of the one before parts
    double noise_floor_m = 0.0005;    // ... counted from at least this spread
    double min_valid_share = 0.3;     // markers seen in fewer frames are left out
};

struct RigidSegments {
    std::vector<std::vector<int>> members;          // per segment: marker columns
    std::vector<int> unused;                        // labelled columns in no segment
    std::vector<double> spread_m;                   // per segment: worst distance std in it
    double cut_m = 0.0;                             // the spread the grouping stopped at
    // Per segment the marker positions of its mean shape, centred on their mean.
    std::vector<std::vector<Eigen::Vector3d>> shape;
};

RigidSegments find_rigid_segments(const MarkerSequence& markers, const RigidSegmentOptions& options = {});

// The pose of every segment in every frame: world = pose * shape point. Frames where fewer than
// three of a segment's markers are seen get a NaN translation.
std::vector<std::vector<Eigen::Isometry3d>> segment_poses(const MarkerSequence& markers, const RigidSegments& segments);
// The rigid transform T minimising sum |T a_i - b_i|^2 over the pairs given (Kabsch); a and b
// the same size, at least three points not on one line for a unique rotation.
Eigen::Isometry3d rigid_fit(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

inline bool pose_valid(const Eigen::Isometry3d& p) { return p.translation().allFinite(); }

}  // namespace huecap
