#include "huecap/stereo/point_uncertainty.hpp"

#include "huecap/error.hpp"

namespace huecap {

StereoUncertainty stereo_uncertainty(const StereoRig& rig, double pixel_sigma) {
    if (!(pixel_sigma > 0)) throw Error("stereo uncertainty: the pixel noise must be positive (got " + std::to_string(pixel_sigma) + ")");
    StereoUncertainty u;
    u.rig_to_world = rig.pose.rotation;
    u.rig_origin = rig.pose.translation;
    u.focal_px = rig.focal_px();
    u.baseline_m = rig.baseline_m();
    u.pixel_sigma = pixel_sigma;
    return u;
}

}  // namespace huecap
