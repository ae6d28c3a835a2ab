#pragma once
// The uncertainty model of a rig's triangulated points (huecap/point_uncertainty.hpp), from the
// rig: its pose, rectified focal length and baseline.
#include "huecap/point_uncertainty.hpp"
#include "huecap/stereo/rig.hpp"

namespace huecap {

// `pixel_sigma`: the centroid noise per view in pixels (> 0). For a calibrated rig the origin is
// the left camera's, half a baseline from the middle: the directions barely differ at capture
// distances.
StereoUncertainty stereo_uncertainty(const StereoRig& rig, double pixel_sigma = 0.3);

}  // namespace huecap
