#pragma once
// Segment shapes: where a joint's children sit against each other, fitted to the subject.
//
// calibrate_bone_lengths scales each offset along the template's direction, so a segment with
// several targeted joints (the pelvis with both hips and the spine, the chest with the neck and
// both shoulders) keeps the template's proportions: a subject whose hips sit 0.175 m apart below
// a pelvis 0.157 m above them gets hips 0.26 m apart, and every frame's fit then trades the
// hips against the spine by centimetres. This fits the whole shape instead: the targets of one
// segment (the joint, when targeted, and its targeted children) are rigid in the model, so their
// mean shape over the take (generalised Procrustes, per-coordinate medians against outliers)
// is the segment, placed in the rest pose by its best rigid fit to the template's.
#include "huecap/skeleton.hpp"
#include "huecap/solve/joint_targets.hpp"

namespace huecap {

struct SegmentShapeOptions {
    int min_frames = 10;   // frames that must see every point of a segment
    int iterations = 4;    // Procrustes rounds
};

// Sets the offsets of the children of every joint that has at least two targeted children and
// three targeted points in all (itself included) seen together, measured (not bridged), in
// min_frames frames. Returns the number of segments refitted.
int fit_segment_shapes(Skeleton& skeleton, const JointTargets& targets, const SegmentShapeOptions& options = {});

}  // namespace huecap
