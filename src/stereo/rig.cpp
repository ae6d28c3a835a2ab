#include "huecap/stereo/rig.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "huecap/error.hpp"

namespace huecap {

namespace {

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
    cv::Matx33d out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
    return out;
}

bool is_rotation(const Eigen::Matrix3d& r) {
    return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
           std::abs(r.determinant() - 1.0) < 1e-6;
}

void check_intrinsics(const CameraIntrinsics& cam, const char* side) {
    if (!cam.K.allFinite() || cam.K(0, 0) <= 0 || cam.K(1, 1) <= 0)
        throw Error(std::string("calibrated rig: the ") + side + " camera matrix needs positive focal lengths");
    const std::size_t n = cam.distortion.size();
    if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
        throw Error(std::string("calibrated rig: the ") + side + " camera has " + std::to_string(n) +
                    " distortion coefficients (OpenCV takes 4, 5, 8, 12 or 14)");
}

}  // namespace

RigPose RigPose::looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d forward = target - eye;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    if (forward.norm() < 1e-12) throw Error("rig pose: the target is at the eye");
    const Eigen::Vector3d z = forward.normalized();
    const Eigen::Vector3d x_raw = z.cross(up);
    if (x_raw.norm() < 1e-9) throw Error("rig pose: cannot look straight up or down");
    const Eigen::Vector3d x = x_raw.normalized();
    const Eigen::Vector3d y = z.cross(x);  // image down
    RigPose pose;
    pose.rotation.col(0) = x;
    pose.rotation.col(1) = y;
    pose.rotation.col(2) = z;
    pose.translation = eye;
    return pose;
}

StereoRig StereoRig::paper() { return parallel(ParallelRigModel{}); }

StereoRig StereoRig::parallel(const ParallelRigModel& m, const RigPose& pose) {
    if (!(m.baseline_mm > 0 && m.focal_mm > 0 && m.sensor_width_mm > 0 && m.sensor_height_mm > 0))
        throw Error("parallel rig: baseline, focal length and sensor size must be positive");
    if (m.width <= 0 || m.height <= 0) throw Error("parallel rig: image size must be positive");
    if (!is_rotation(pose.rotation)) throw Error("rig pose: rotation is not a proper rotation matrix");
    StereoRig rig;
    rig.model_ = Model::parallel;
    rig.parallel_ = m;
    rig.pose = pose;
    Rectification& r = rig.rect_;
    r.P_left << m.fx_px(), 0, m.cx_px(), 0, 0, m.fy_px(), m.cy_px(), 0, 0, 0, 1, 0;
    r.P_right = r.P_left;
    r.P_right(0, 3) = -m.fx_px() * m.baseline_mm / 1000.0;
    rig.disparity_sign_ = 1;
    return rig;
}

StereoRig StereoRig::calibrated(const CalibratedRigModel& m, const RigPose& pose) {
    if (m.width <= 0 || m.height <= 0) throw Error("calibrated rig: image size must be positive");
    check_intrinsics(m.left, "left");
    check_intrinsics(m.right, "right");
    if (!is_rotation(m.R)) throw Error("calibrated rig: R is not a proper rotation matrix");
    if (!m.T.allFinite() || m.T.norm() <= 0) throw Error("calibrated rig: the baseline T is zero");
    if (!is_rotation(pose.rotation)) throw Error("rig pose: rotation is not a proper rotation matrix");

    StereoRig rig;
    rig.model_ = Model::calibrated;
    rig.calibrated_ = m;
    rig.pose = pose;

    const cv::Size size(m.width, m.height);
    const cv::Mat K1(to_cv(m.left.K)), K2(to_cv(m.right.K)), R(to_cv(m.R));
    const cv::Mat D1(m.left.distortion, true), D2(m.right.distortion, true);
    const cv::Mat T = (cv::Mat_<double>(3, 1) << m.T.x(), m.T.y(), m.T.z());
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(K1, D1, K2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);
    Rectification& r = rig.rect_;
    cv::cv2eigen(R1, r.R_left);
    cv::cv2eigen(R2, r.R_right);
    cv::cv2eigen(P1, r.P_left);
    cv::cv2eigen(P2, r.P_right);
    cv::cv2eigen(Q, r.Q);
    if (std::abs(r.P_right(1, 3)) > std::abs(r.P_right(0, 3)))
        throw Error("calibrated rig: the cameras are stacked vertically; huecap matches along rows, "
                    "so mount them side by side");
    rig.disparity_sign_ = r.P_right(0, 3) < 0 ? 1 : -1;
    cv::initUndistortRectifyMap(K1, D1, R1, P1, size, CV_32FC1, r.map_left_x, r.map_left_y);
    cv::initUndistortRectifyMap(K2, D2, R2, P2, size, CV_32FC1, r.map_right_x, r.map_right_y);
    return rig;
}

const ParallelRigModel& StereoRig::parallel_model() const {
    if (model_ != Model::parallel) throw Error("the rig is a calibrated rig, not the parallel model");
    return parallel_;
}

const CalibratedRigModel& StereoRig::calibration() const {
    if (model_ != Model::calibrated) throw Error("the rig is the parallel model, not a calibration");
    return calibrated_;
}

int StereoRig::width() const { return model_ == Model::parallel ? parallel_.width : calibrated_.width; }
int StereoRig::height() const { return model_ == Model::parallel ? parallel_.height : calibrated_.height; }

double StereoRig::baseline_m() const {
    return model_ == Model::parallel ? parallel_.baseline_mm / 1000.0 : calibrated_.T.norm();
}

double StereoRig::focal_px() const { return rect_.P_left(0, 0); }

Eigen::Vector3d StereoRig::rig_to_world(const Eigen::Vector3d& p) const {
    return pose.rotation * p + pose.translation;
}

Eigen::Vector3d StereoRig::world_to_rig(const Eigen::Vector3d& w) const {
    return pose.rotation.transpose() * (w - pose.translation);
}

Eigen::Vector2d StereoRig::rectify(StereoSide side, const Eigen::Vector2d& pixel) const {
    if (model_ == Model::parallel) return pixel;
    const bool left = side == StereoSide::left;
    const CameraIntrinsics& cam = left ? calibrated_.left : calibrated_.right;
    const cv::Mat K(to_cv(cam.K)), D(cam.distortion, true);
    cv::Mat R, P;
    cv::eigen2cv(Eigen::Matrix3d(left ? rect_.R_left : rect_.R_right), R);
    cv::eigen2cv(Eigen::Matrix<double, 3, 4>(left ? rect_.P_left : rect_.P_right), P);
    std::vector<cv::Point2d> in{{pixel.x(), pixel.y()}}, out;
    // The default five iterations leave ~0.01 px near the corners of a wide lens.
    cv::undistortPoints(in, out, K, D, R, P, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-10));
    return {out[0].x, out[0].y};
}

CameraView StereoRig::camera_view(StereoSide side) const {
    CameraView view;
    view.width = width();
    view.height = height();
    const Eigen::Isometry3d world_to_rig_tf = [&] {
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.linear() = pose.rotation.transpose();
        t.translation() = -pose.rotation.transpose() * pose.translation;
        return t;
    }();
    Eigen::Isometry3d rig_to_camera = Eigen::Isometry3d::Identity();
    if (model_ == Model::parallel) {
        const ParallelRigModel& m = parallel_;
        view.K << m.fx_px(), 0, m.cx_px(), 0, m.fy_px(), m.cy_px(), 0, 0, 1;
        const double half_b = m.baseline_mm / 2000.0;
        rig_to_camera.translation() = Eigen::Vector3d(side == StereoSide::left ? half_b : -half_b, 0, 0);
    } else {
        const CameraIntrinsics& cam = side == StereoSide::left ? calibrated_.left : calibrated_.right;
        view.K = cam.K;
        view.distortion = cam.distortion;
        if (side == StereoSide::right) {
            rig_to_camera.linear() = calibrated_.R;
            rig_to_camera.translation() = calibrated_.T;
        }
    }
    view.world_to_camera = rig_to_camera * world_to_rig_tf;
    return view;
}

StereoProjection project(const StereoRig& rig, const Eigen::Vector3d& world_point) {
    StereoProjection out;
    const Eigen::Vector3d p = rig.world_to_rig(world_point);
    out.depth_m = p.z();
    auto inside = [&](const Eigen::Vector2d& px) {
        return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < rig.width() - 0.5 && px.y() < rig.height() - 0.5;
    };
    if (rig.model() == StereoRig::Model::parallel) {
        const ParallelRigModel& m = rig.parallel_model();
        // Eq. 5 in mm (image plane in front of the lens), then mm -> px about the image centre.
        const double x = p.x() * 1000.0, y = p.y() * 1000.0, z = p.z() * 1000.0;
        const double b = m.baseline_mm, f = m.focal_mm;
        const double u_l = f * (x + b / 2) / z, u_r = f * (x - b / 2) / z, v = f * y / z;
        const double sx = m.width / m.sensor_width_mm, sy = m.height / m.sensor_height_mm;
        out.left = {m.cx_px() + u_l * sx, m.cy_px() + v * sy};
        out.right = {m.cx_px() + u_r * sx, m.cy_px() + v * sy};
        out.in_front = z > 0;
    } else {
        const CalibratedRigModel& m = rig.calibration();
        const Eigen::Vector3d pr = m.R * p + m.T;
        out.in_front = p.z() > 0 && pr.z() > 0;
        std::vector<cv::Point3d> obj{{p.x(), p.y(), p.z()}};
        std::vector<cv::Point2d> img;
        const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
        cv::projectPoints(obj, zero, zero, cv::Mat(to_cv(m.left.K)), cv::Mat(m.left.distortion, true), img);
        out.left = {img[0].x, img[0].y};
        cv::Mat rvec;
        cv::Rodrigues(cv::Mat(to_cv(m.R)), rvec);
        const cv::Mat tvec = (cv::Mat_<double>(3, 1) << m.T.x(), m.T.y(), m.T.z());
        cv::projectPoints(obj, rvec, tvec, cv::Mat(to_cv(m.right.K)), cv::Mat(m.right.distortion, true), img);
        out.right = {img[0].x, img[0].y};
    }
    out.in_left_image = out.in_front && inside(out.left);
    out.in_right_image = out.in_front && inside(out.right);
    return out;
}

}  // namespace huecap
