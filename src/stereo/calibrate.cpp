#include "huecap/stereo/calibrate.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "huecap/error.hpp"
#include "huecap/io/size_text.hpp"
#include "huecap/io/units.hpp"

namespace huecap {

namespace {

Eigen::Matrix3d to_eigen(const cv::Mat& m) {
    Eigen::Matrix3d out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = m.at<double>(r, c);
    return out;
}

std::vector<double> to_vector(const cv::Mat& m) {
    std::vector<double> v;
    for (int i = 0; i < static_cast<int>(m.total()); ++i) v.push_back(m.at<double>(i));
    return v;
}

}  // namespace

ChessboardSpec parse_board(const std::string& board, const std::string& square) {
    ChessboardSpec spec;
    parse_whole_size(board, "--board", "9x6 (inner corners, COLUMNSxROWS)", 1000, spec.columns, spec.rows);
    if (spec.columns < 2 || spec.rows < 2)
        throw Error("--board '" + board + "': a board needs at least 2x2 inner corners");
    spec.square_m = parse_length_m(square, "--square", "mm");
    return spec;
}

std::optional<std::vector<cv::Point2f>> find_chessboard(const cv::Mat& grey, const ChessboardSpec& board) {
    std::vector<cv::Point2f> corners;
    const cv::Size pattern(board.columns, board.rows);
    const bool found = cv::findChessboardCorners(
        grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (!found) return std::nullopt;
    cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
    return corners;
}

StereoCalibration calibrate_stereo(const std::vector<BoardPair>& pairs, int width, int height,
                                   const ChessboardSpec& board) {
    if (pairs.size() < 3)
        throw Error("stereo calibration needs the board in at least 3 image pairs, found it in " +
                    std::to_string(pairs.size()));
    std::vector<cv::Point3f> corners3d;
    for (int r = 0; r < board.rows; ++r)
        for (int c = 0; c < board.columns; ++c)
            corners3d.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.0f);
    const std::size_t n_corners = corners3d.size();
    std::vector<std::vector<cv::Point3f>> object(pairs.size(), corners3d);
    std::vector<std::vector<cv::Point2f>> left, right;
    for (const BoardPair& p : pairs) {
        if (p.left.size() != n_corners || p.right.size() != n_corners)
            throw Error("stereo calibration: every pair needs " + std::to_string(n_corners) + " corners in each view");
        left.push_back(p.left);
        right.push_back(p.right);
    }
    const cv::Size size(width, height);
    StereoCalibration out;
    cv::Mat K1, D1, K2, D2, R, T, E, F, per_view;
    std::vector<cv::Mat> rv, tv;
    try {
        // Each camera alone first (k1 k2 p1 p2 k3), then refine everything jointly.
        out.left_rms_px = cv::calibrateCamera(object, left, size, K1, D1, rv, tv);
        out.right_rms_px = cv::calibrateCamera(object, right, size, K2, D2, rv, tv);
        out.model.rms_px = cv::stereoCalibrate(
            object, left, right, K1, D1, K2, D2, size, R, T, E, F, per_view, cv::CALIB_USE_INTRINSIC_GUESS,
            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
    } catch (const cv::Exception& e) {
        throw Error(std::string("OpenCV calibration failed: ") + e.what());
    }
    if (!std::isfinite(out.model.rms_px)) throw Error("stereo calibration did not converge");
    out.model.width = width;
    out.model.height = height;
    out.model.left = {to_eigen(K1), to_vector(D1)};
    out.model.right = {to_eigen(K2), to_vector(D2)};
    out.model.R = to_eigen(R);
    out.model.T = Eigen::Vector3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
    // perViewErrors is per pair and per camera (RMS px); combine the two views.
    for (int i = 0; i < per_view.rows; ++i) {
        const double a = per_view.at<double>(i, 0), b = per_view.at<double>(i, 1);
        out.pair_rms_px.push_back(std::sqrt((a * a + b * b) / 2));
    }
    return out;
}

}  // namespace huecap
