#pragma once
// Skeleton calibration: the template's bone lengths fitted to a subject. For every joint with a
// target, the distance to its nearest targeted ancestor is measured in each frame where both
// are seen; the median over frames (robust to mislabelled or noisy frames) divided by the
// template's rest distance scales the offsets between them. Directions stay the template's, so
// the rest pose stays a T-pose. Offsets no target reaches take the median scale of all others.
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/skeleton.hpp"
#include "huecap/solve/joint_targets.hpp"

namespace huecap {

struct BoneCalibration {
    Skeleton skeleton;            // the template with scaled offsets
    std::vector<double> scale;    // per joint: factor applied to its offset
    std::vector<int> samples;     // per joint: frames measured for it (0 = took the median scale)
    double overall_scale = 1.0;   // median of the measured factors
};

// Throws Error when no bone can be measured (no frame sees both ends of any bone).
// True when some frame sees both ends of a bone between targeted joints: calibrate_bone_lengths
// has something to measure (a take of isolated joints keeps the template's lengths).
bool measurable_bones(const Skeleton& skeleton, const JointTargets& targets);
BoneCalibration calibrate_bone_lengths(const Skeleton& skeleton, const JointTargets& targets);

// Second pass, after a first solve of the same targets with `skeleton`: a targeted joint whose
// parent has no target of its own (a clavicle before the shoulder, the lumbar joint before the
// chest) takes as its bone length the median distance from the parent's solved position to the
// joint's target, so that the parent's swing can reach the target. Returns the joints changed.
int refine_bone_lengths(Skeleton& skeleton, const JointTargets& targets, const Clip& solved);

}  // namespace huecap
