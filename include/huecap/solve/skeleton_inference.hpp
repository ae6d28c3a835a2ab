#pragma once
// A skeleton and marker set from the markers' own motion, for files no shipped set fits (Kirk,
// O'Brien and Forsyth, CVPR 2005): rigid segments by how little their markers' mutual distances
// vary (rigid_segments.hpp), a joint centre between every pair of segments by least squares on
// their relative motion (joint_centre_fit.hpp), the tree that joins them at least cost (a
// minimum spanning tree over the joint fits' rms), rooted at its centre. Joints are named by
// body role where the geometry allows: a root with limbs going down is the pelvis and they are
// legs (hip, knee, ankle, toe); a segment above it with lateral chains is the chest with arms
// (shoulder, elbow, wrist, hand) and the chain going up the neck and head; left is up x forward,
// forward the way the feet point (or the take moves). Other joints are joint_N.
//
// Every joint's target follows the segment it moves, as a fixed point in the frame of three of
// that segment's markers (`cluster` + `cluster_offset` in the set), so the set and skeleton can
// be saved, edited and used again with --markerset.
#include <string>
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/solve/joint_centre_fit.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/rigid_segments.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct InferredSkeleton {
    MarkerSet set;
    SkeletonTemplate skeleton;
    RigidSegments segments;
    std::vector<int> segment_parent;           // per segment: its parent in the tree, -1 for the root
    std::vector<std::string> segment_joint;    // per segment: the skeleton joint that moves it
    std::vector<JointCentreFit> joint_fits;    // per segment: the fit to its parent (root: empty)
    std::vector<std::string> unused_markers;   // labels in no segment
    std::string summary;                       // one line: segments, joints, fit
};

// Throws Error when the markers form fewer than two rigid segments of three or more markers.
InferredSkeleton infer_skeleton(const MarkerSequence& markers, const RigidSegmentOptions& options = {});

}  // namespace huecap
