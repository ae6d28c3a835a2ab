#pragma once
// A stereo rig: the paper's parallel camera model (fig. 9) or a full OpenCV calibration, plus
// where the rig stands in huecap's world. Saved as a versioned JSON file (rig.json).
//
// Frames, all right-handed:
// - Pixels follow OpenCV (and huecap::Blob): x right, y down, the centre of pixel (0, 0) at
//   (0, 0), so the image centre of an N x M image is ((N-1)/2, (M-1)/2).
// - The rig frame follows the camera convention: x right, y down, z forward along the optical
//   axes, metres. For the parallel model its origin is the middle of the baseline (the paper's
//   O_w), the left camera at x = -b/2 and the right at x = +b/2. For a calibrated rig it is the
//   left camera's own (unrectified) frame, as OpenCV's stereoCalibrate gives R and T.
// - The world is huecap's: metres, Y up. world = pose.rotation * rig + pose.translation. The
//   default pose, diag(1, -1, -1) and no translation, maps rig x -> world X, rig y (down) ->
//   world -Y, rig z (forward) -> world -Z: the rig at the origin looking down -Z (glTF's
//   camera convention).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <limits>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace huecap {

// The paper's parallel rig, lengths in mm as the paper gives them (section 6).
struct ParallelRigModel {
    double baseline_mm = 240.0;      // b
    double focal_mm = 8.0;           // f
    double sensor_width_mm = 4.8;    // alpha
    double sensor_height_mm = 3.6;   // beta
    int width = 640;                 // N
    int height = 480;                // M

    double fx_px() const { return focal_mm * width / sensor_width_mm; }   // f N / alpha
    double fy_px() const { return focal_mm * height / sensor_height_mm; } // f M / beta
    double cx_px() const { return (width - 1) / 2.0; }
    double cy_px() const { return (height - 1) / 2.0; }
};

// One camera of a calibrated rig: pinhole intrinsics and OpenCV distortion coefficients
// (k1 k2 p1 p2 [k3 [k4 k5 k6 ...]]).
struct CameraIntrinsics {
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    std::vector<double> distortion;
};

// A full calibration as cv::stereoCalibrate gives it: a point X in the left camera frame is
// R X + T in the right camera frame. T in metres.
struct CalibratedRigModel {
    int width = 0;
    int height = 0;
    CameraIntrinsics left;
    CameraIntrinsics right;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d T = Eigen::Vector3d::Zero();
    double rms_px = std::numeric_limits<double>::quiet_NaN();  // stereo RMS, for the record
};

// Derived on load from a CalibratedRigModel by cv::stereoRectify (alpha 0, zero disparity at
// infinity) and cv::initUndistortRectifyMap. For a parallel rig: identities, no maps.
struct Rectification {
    Eigen::Matrix3d R_left = Eigen::Matrix3d::Identity();   // left camera -> rectified left
    Eigen::Matrix3d R_right = Eigen::Matrix3d::Identity();  // right camera -> rectified right
    Eigen::Matrix<double, 3, 4> P_left = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix<double, 3, 4> P_right = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();  // (x, y, disparity, 1) -> homogeneous point
    cv::Mat map_left_x, map_left_y, map_right_x, map_right_y;  // CV_32FC1, empty when parallel
};

// Rig frame -> world: world = rotation * rig + translation (metres).
struct RigPose {
    Eigen::Matrix3d rotation = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();

    // The rig's centre at `eye` (world), optical axes towards `target`, image rows level
    // (rig x horizontal). Throws Error when target is straight above or below the eye.
    static RigPose looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);
};

enum class StereoSide { left, right };

// One camera as a renderer needs it: intrinsics, distortion and its pose in the world.
struct CameraView {
    int width = 0;
    int height = 0;
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    std::vector<double> distortion;  // empty for the parallel model
    // camera = world_to_camera * world, camera frame x right, y down, z forward (OpenCV).
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
};

class StereoRig {
public:
    enum class Model { parallel, calibrated };

    // The paper's rig: 640x480, f 8 mm, 4.8 x 3.6 mm sensor, b 240 mm, default pose.
    static StereoRig paper();
    // Throws Error on non-positive lengths or sizes.
    static StereoRig parallel(const ParallelRigModel& model, const RigPose& pose = {});
    // Computes the rectification and its maps. Throws Error on a degenerate calibration or a
    // vertical rig (huecap matches along rows).
    static StereoRig calibrated(const CalibratedRigModel& model, const RigPose& pose = {});

    Model model() const { return model_; }
    // Throw Error when the rig is of the other model.
    const ParallelRigModel& parallel_model() const;
    const CalibratedRigModel& calibration() const;
    const Rectification& rectification() const { return rect_; }

    int width() const;
    int height() const;
    double baseline_m() const;
    // Focal length of the rectified cameras in pixels along x (f N / alpha for the paper's rig).
    double focal_px() const;
    // K of eq. 10-11 in px * m: disparity in px = disparity_constant() / depth in m.
    double disparity_constant() const { return focal_px() * baseline_m(); }
    // +1 when a point in front of the rig appears further right in the left (rectified) image
    // than in the right one (x_left > x_right, the usual left/right order), -1 when the cameras
    // were given the other way round.
    int disparity_sign() const { return disparity_sign_; }

    RigPose pose;

    Eigen::Vector3d rig_to_world(const Eigen::Vector3d& rig_point) const;
    Eigen::Vector3d world_to_rig(const Eigen::Vector3d& world_point) const;

    // Raw (distorted, unrectified) pixel -> rectified pixel of that side. Identity for the
    // parallel model.
    Eigen::Vector2d rectify(StereoSide side, const Eigen::Vector2d& pixel) const;
    CameraView camera_view(StereoSide side) const;

private:
    Model model_ = Model::parallel;
    ParallelRigModel parallel_;
    CalibratedRigModel calibrated_;
    Rectification rect_;
    int disparity_sign_ = 1;
};

struct StereoProjection {
    Eigen::Vector2d left = Eigen::Vector2d::Zero();   // raw pixel in the left image
    Eigen::Vector2d right = Eigen::Vector2d::Zero();  // raw pixel in the right image
    double depth_m = 0.0;  // along the rig's optical axes (rig z)
    bool in_front = false; // in front of both cameras
    bool in_left_image = false;
    bool in_right_image = false;
    bool visible() const { return in_front && in_left_image && in_right_image; }
};

// World point (metres, Y up) -> pixels in both views. Parallel model: eq. 5 with pixels
// u_px = cx + u_mm N / alpha, v_px = cy + v_mm M / beta. Calibrated: cv::projectPoints with
// each camera's K and distortion.
StereoProjection project(const StereoRig& rig, const Eigen::Vector3d& world_point);

// rig.json, format "huecap-rig", version 1. Loading throws ParseError naming the file and the
// offending key for malformed JSON, a missing field, a wrong type or an unknown version.
inline constexpr int kRigFileVersion = 1;
std::string rig_to_json(const StereoRig& rig);
StereoRig rig_from_json(const std::string& text, const std::string& source_name);
StereoRig load_rig(const std::filesystem::path& path);
void save_rig(const StereoRig& rig, const std::filesystem::path& path);  // atomic

}  // namespace huecap
