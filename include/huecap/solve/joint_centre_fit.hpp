#pragma once
// The centre of rotation between two segments from their poses over a take (SCoRE, Ehrig et al.,
// J Biomech 2006): the point c_a fixed in segment a and c_b fixed in segment b that stay together,
//
//     minimise  sum_f | T_a,f c_a - T_b,f c_b |^2  +  lambda * (|c_a - m_a|^2 + |c_b - m_b|^2)
//
// a linear least-squares problem in six unknowns. For a ball joint the data fix both points;
// for a hinge (a knee, an elbow) every point on the axis fits, and the small pull lambda towards
// m (the midpoint of the two segments' centres, in each one's frame) picks the point of the axis
// nearest the limb, which is the axis fit of a hinge. `hinge_ratio` (smallest over largest
// eigenvalue of the data term) says which case it was: near 0 for a hinge.
#include <Eigen/Geometry>
#include <vector>

namespace huecap {

struct JointCentreFit {
    Eigen::Vector3d in_a = Eigen::Vector3d::Zero();  // in segment a's frame
    Eigen::Vector3d in_b = Eigen::Vector3d::Zero();  // in segment b's frame
    double rms_m = 0.0;        // rms distance between the two predictions of the centre
    int frames = 0;            // frames that saw both segments
    double hinge_ratio = 0.0;
    // The least determined direction of c_a (the hinge axis, in segment a's frame, for a hinge).
    Eigen::Vector3d axis_in_a = Eigen::Vector3d::UnitX();
};

// Poses per frame (invalid frames have a NaN translation). At most `max_frames` frames, evenly
// spread, enter the fit. frames == 0 when no frame sees both.
JointCentreFit fit_joint_centre(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b,
                                int max_frames = 800);

}  // namespace huecap
