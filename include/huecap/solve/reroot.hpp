#pragma once
// Rigs whose root stays put while a joint below it carries the motion: Bandai-Namco's BVH files
// keep joint_Root at the origin and move Hips through its own position channels. The solver
// solves one free position per frame, at the root; such a rig is solved re-rooted at the
// translating joint (its subtree alone, that joint the root) and the result put back into the
// rig's own layout: the joints above it (and beside its subtree) at rest, its translation
// relative to its parent, every channel list as the rig had it.
//
// Only the shallowest translating joint below a still root is freed; a joint deeper in its
// subtree that also translates is solved as a fixed bone.
#include "huecap/clip.hpp"
#include "huecap/solve/solve.hpp"

namespace huecap {

// The joint to re-root at: the first joint below the root with `translates` set whose
// ancestors, the root included, do not translate. -1 when there is none.
int free_joint_below_root(const Skeleton& skeleton);

// `joint` and its descendants as a template of their own: `joint` the root, with its rest-pose
// world position as offset; hinges and roles follow their joints (roles outside are unset).
SkeletonTemplate subtree_template(const SkeletonTemplate& full, int joint);

// A clip of subtree_template(full, joint) put back into `full`: the subtree's offsets (as
// calibrated) and poses, the other joints at rest, `joint` translated relative to its parent.
Clip clip_in_full_rig(const Clip& subtree, const Skeleton& full, int joint);

// solve_markers on the subtree of `joint`, result in the full rig's layout. The report and
// targets are the subtree's (bone lengths of its bones, not of the free joint's offset); the
// marker set's joints outside the subtree are left out.
SolveResult solve_rerooted(const MarkerSequence& markers, const MarkerSet& set, const SkeletonTemplate& skeleton,
                           int joint, const SolveOptions& options, const MarkerSequence* static_trial);

}  // namespace huecap
