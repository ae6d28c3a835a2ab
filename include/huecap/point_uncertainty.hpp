#pragma once
// How sure a stereo rig is of the points it triangulates, as plain numbers: what the capture
// knows and the solver weighs its targets by, without either knowing the other.
//
// A point X in the rig frame (origin between the cameras, z along the optical axes) at depth z
// comes from a disparity D = f b / z px: a disparity error dD moves its depth by the eq. 11 step
// (depth_step_m) and the point along its own ray by |X| / z times that, and an error in the mean
// image position moves it across by z / f per pixel. With independent pixel noise sigma in each
// view, the disparity has sigma sqrt(2) and the mean image position sigma / sqrt(2):
//     along the ray:  |X| / z * depth_step_m(f b, z, sqrt(2) sigma)   (about |X| z sqrt(2) sigma / (f b))
//     across it:      z sigma / (sqrt(2) f)
// For the paper's rig at 6 m the first is about 50 times the second (60 mm against 1.2 mm at
// 0.3 px); an isotropic part for what the disparity does not explain is added to both.
#include <Eigen/Core>
#include <cmath>

#include "huecap/depth_step.hpp"

namespace huecap {

struct StereoUncertainty {
    Eigen::Matrix3d rig_to_world = Eigen::Matrix3d::Identity();  // rotation of the rig pose
    Eigen::Vector3d rig_origin = Eigen::Vector3d::Zero();         // the rig's origin in the world, m
    double focal_px = 0.0;     // f of the rectified cameras
    double baseline_m = 0.0;   // b
    double pixel_sigma = 0.3;  // centroid noise per view, px
    // What the disparity does not explain, the same in every direction: a marker's offset from
    // the joint it stands for, blur, a partly hidden disc. Added to the covariance.
    double isotropic_sigma_m = 0.01;

    bool valid() const { return focal_px > 0 && baseline_m > 0 && pixel_sigma > 0; }

    // World covariance (m^2) of a point triangulated at `world`; a point at or behind the rig
    // plane gets the covariance of one 1 cm in front.
    Eigen::Matrix3d covariance(const Eigen::Vector3d& world) const {
        Eigen::Vector3d x = rig_to_world.transpose() * (world - rig_origin);
        const double z = std::max(x.z(), 0.01);
        const Eigen::Vector3d ray = x.normalized();
        const double along = x.norm() / z * depth_step_m(focal_px * baseline_m, z, std::sqrt(2.0) * pixel_sigma);
        const double across = z * pixel_sigma / (std::sqrt(2.0) * focal_px);
        const Eigen::Matrix3d rig = across * across * (Eigen::Matrix3d::Identity() - ray * ray.transpose()) +
                                    along * along * ray * ray.transpose();
        return rig_to_world * rig * rig_to_world.transpose() +
               isotropic_sigma_m * isotropic_sigma_m * Eigen::Matrix3d::Identity();
    }
};

}  // namespace huecap
