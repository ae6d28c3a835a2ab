#pragma once
// Joint targets weighed by the uncertainty of the points they come from.
#include "huecap/point_uncertainty.hpp"
#include "huecap/solve/joint_targets.hpp"

namespace huecap {

// Fills targets.shapes and targets.noise_m from a stereo rig's model: every target (measured or
// bridged) gets the inverse of the covariance of a point triangulated where it is, relative to
// the reference noise noise_m, the across-ray sigma at the targets' median depth. A joint target
// built from several markers is treated as one point at its place (its markers lie close
// together and at about the same depth, so their covariances share their shape). Marker files
// from other systems carry no such model and keep isotropic weights. Throws Error when the
// model is not valid().
void weigh_by_stereo_uncertainty(JointTargets& targets, const StereoUncertainty& model);

}  // namespace huecap
