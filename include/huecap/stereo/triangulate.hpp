#pragma once
// Triangulation of one left/right match and the depth it can resolve (paper eq. 6, 7, 10, 11).
#include <Eigen/Core>
#include <vector>

#include "huecap/stereo/rig.hpp"

namespace huecap {

struct StereoPoint {
    Eigen::Vector3d rig = Eigen::Vector3d::Zero();    // rig frame, metres
    Eigen::Vector3d world = Eigen::Vector3d::Zero();  // world, metres, Y up
    double disparity_px = 0.0;      // rectified x_left - x_right, times the rig's disparity sign
    double row_mismatch_px = 0.0;   // rectified y_left - y_right
    double depth_resolution_m = 0.0;  // eq. 11 at this depth: depth change for one pixel of disparity
};

// From rectified pixels (rig.rectify(), or raw pixels for the parallel model). Parallel model:
// eq. 7 with pixel -> mm about the image centre; calibrated: the rectified reprojection Q,
// rotated back into the left camera frame. Throws Error when the disparity is not positive
// (the point would be at or beyond infinity).
StereoPoint triangulate_rectified(const StereoRig& rig, const Eigen::Vector2d& left,
                                  const Eigen::Vector2d& right);
// From raw pixels: rectifies both, then triangulate_rectified().
StereoPoint triangulate(const StereoRig& rig, const Eigen::Vector2d& left_raw,
                        const Eigen::Vector2d& right_raw);

// z = K / D with K = rig.disparity_constant() (eq. 6 in pixels): metres.
double depth_from_disparity(const StereoRig& rig, double disparity_px);
// Eq. 10: the whole-pixel disparity the paper measures, floor(K / z).
int pixel_disparity(const StereoRig& rig, double depth_m);
// Eq. 11: the depth step from disparity D to D + 1 at depth z, z^2 / (K + z) (metres; K in
// px m, one pixel of disparity). It shrinks as the baseline and the resolution grow.
double depth_resolution(const StereoRig& rig, double depth_m);

// One row of the paper's Table 5.
struct DepthTableRow {
    int disparity_px = 0;
    double depth_m = 0.0;
    double step_to_next_m = 0.0;      // z(D) - z(D+1), eq. 11
    double step_from_previous_m = 0.0;  // z(D-1) - z(D): the larger, farther-side step
};
// Rows for D = first..last px (inclusive, first >= 1).
std::vector<DepthTableRow> depth_table(const StereoRig& rig, int first_px, int last_px);

}  // namespace huecap
