#pragma once
// Eq. 11 of the paper, the one place it is written: how far the depth of a stereo point moves
// when its disparity changes. With K = f b (px m, the rig's disparity constant) a point at depth
// z has disparity D = K / z px; a disparity larger by s px puts it at K / (D + s), nearer by
//     z - K / (D + s) = z^2 s / (K + z s).
// One pixel (s = 1) is the depth resolution the triangulation reports and the paper's Table 5
// lists; a fraction of a pixel (the centroid noise) is the depth spread the solver weighs by.
namespace huecap {

inline double depth_step_m(double disparity_constant_px_m, double depth_m, double disparity_step_px = 1.0) {
    return depth_m * depth_m * disparity_step_px / (disparity_constant_px_m + depth_m * disparity_step_px);
}

}  // namespace huecap
