#pragma once
// Retargeting: a motion on one skeleton (the solver's output, a BVH, an FBX take) played by a rig
// with other joint names, proportions and rest pose (T-pose versus A-pose).
//
// - Joints are paired by name maps (joint_pairing.hpp); unpaired target joints stay at rest relative
//   to their parent.
// - Rotations are transferred in world space relative to each rig's rest pose, after aligning the
//   rests bone by bone: for a paired target joint, the rotation A that turns its rest bone
//   directions (towards its nearest paired descendants) onto the source's, a best-fit rotation when
//   there are several (the pelvis: spine and both hips), so an A-pose arm follows a T-pose arm.
//   World rotation on the target = source world rotation (relative to its rest) * A.
//   Bend angles between paired bones are thus the source's (up to the foot placement below). Feet (ankle, toe) are aligned
//   by heading only: both rests stand flat on the floor, and a foot's slope is the rig's build.
// - Root translation (carried by the joint paired with the source's pelvis) is the source's,
//   relative to its rest position and scaled by the ratio of leg lengths (hip-knee-ankle), falling
//   back to the ratio of rest heights when the legs are not paired. It is applied at the midpoint
//   of the hip joints, where the legs hang from, so that pelvis builds that differ (CMU's hip
//   joints sit 9 cm below its pelvis joint, a Mixamo rig's 5 cm) do not lift or sink the feet
//   when the pelvis tilts.
// - Floor: the target's root height is offset once, so that its lowest foot joint is at its rest
//   height (on the floor) at the height the feet rest on most often (the densest 2 %-of-leg-length
//   window among the lower half of the frames' lowest foot heights: flat-foot stance in a walk).
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/import/joint_pairing.hpp"

namespace huecap {

struct RetargetOptions {
    bool align_floor = true;
    // Two-bone placement of each paired leg: the ankle goes where the source's ankle is relative
    // to its hip joint, scaled, turning hip and knee in the knee's own bending plane. Thigh and
    // shank proportions differ between rigs; without it a crouching foot sinks or floats.
    bool place_feet = true;
};

struct RetargetReport {
    std::string source_scheme, target_scheme;
    int mapped = 0;
    std::vector<std::string> unmapped;  // target joints left at rest
    double scale = 1.0;                 // target / source leg length
    double floor_offset = 0.0;          // metres added to the root height by the floor alignment
};

// The result has the target skeleton (the joint carrying the root translation gets position
// channels), the source's rate and frame count. Throws Error when nothing is paired or the
// skeletons are empty.
Clip retarget(const Clip& source, const Skeleton& target, const JointPairing& pairing,
              const RetargetOptions& options = {}, RetargetReport* report = nullptr);

}  // namespace huecap
