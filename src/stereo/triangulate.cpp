#include "huecap/stereo/triangulate.hpp"

#include <cmath>

#include "huecap/depth_step.hpp"
#include "huecap/error.hpp"

namespace huecap {

StereoPoint triangulate_rectified(const StereoRig& rig, const Eigen::Vector2d& left,
                                  const Eigen::Vector2d& right) {
    StereoPoint out;
    out.disparity_px = rig.disparity_sign() * (left.x() - right.x());
    out.row_mismatch_px = left.y() - right.y();
    if (!(out.disparity_px > 0))
        throw Error("cannot triangulate a match with disparity " + std::to_string(out.disparity_px) +
                    " px: the point would be at or beyond infinity");
    if (rig.model() == StereoRig::Model::parallel) {
        // Eq. 7 on the image plane in mm (the paper's units), principal point at the centre.
        const ParallelRigModel& m = rig.parallel_model();
        const double mm_x = m.sensor_width_mm / m.width, mm_y = m.sensor_height_mm / m.height;
        const double ul = (left.x() - m.cx_px()) * mm_x, ur = (right.x() - m.cx_px()) * mm_x;
        const double vl = (left.y() - m.cy_px()) * mm_y, vr = (right.y() - m.cy_px()) * mm_y;
        const double D = ul - ur;  // eq. 6
        const double b = m.baseline_mm;
        out.rig = Eigen::Vector3d(b / 2 * (ul + ur) / D, b / 2 * (vl + vr) / D, b * m.focal_mm / D) / 1000.0;
    } else {
        // Rectified reprojection: (x, y, d, 1) -> Q -> rectified left frame -> left camera frame.
        const Rectification& r = rig.rectification();
        const Eigen::Vector4d h =
            r.Q * Eigen::Vector4d(left.x(), (left.y() + right.y()) / 2, left.x() - right.x(), 1.0);
        out.rig = r.R_left.transpose() * (h.head<3>() / h.w());
    }
    out.world = rig.rig_to_world(out.rig);
    out.depth_resolution_m = depth_resolution(rig, out.rig.z());
    return out;
}

StereoPoint triangulate(const StereoRig& rig, const Eigen::Vector2d& left_raw,
                        const Eigen::Vector2d& right_raw) {
    return triangulate_rectified(rig, rig.rectify(StereoSide::left, left_raw),
                                 rig.rectify(StereoSide::right, right_raw));
}

double depth_from_disparity(const StereoRig& rig, double disparity_px) {
    return rig.disparity_constant() / disparity_px;
}

int pixel_disparity(const StereoRig& rig, double depth_m) {
    return static_cast<int>(std::floor(rig.disparity_constant() / depth_m));
}

double depth_resolution(const StereoRig& rig, double depth_m) {
    return depth_step_m(rig.disparity_constant(), depth_m);
}

std::vector<DepthTableRow> depth_table(const StereoRig& rig, int first_px, int last_px) {
    if (first_px < 1 || last_px < first_px)
        throw Error("depth table: disparities must run from at least 1 px upwards (got " +
                    std::to_string(first_px) + ".." + std::to_string(last_px) + ")");
    std::vector<DepthTableRow> rows;
    for (int d = first_px; d <= last_px; ++d) {
        DepthTableRow row;
        row.disparity_px = d;
        row.depth_m = depth_from_disparity(rig, d);
        row.step_to_next_m = depth_resolution(rig, row.depth_m);
        row.step_from_previous_m = d > 1 ? depth_from_disparity(rig, d - 1) - row.depth_m
                                         : std::numeric_limits<double>::infinity();
        rows.push_back(row);
    }
    return rows;
}

}  // namespace huecap
