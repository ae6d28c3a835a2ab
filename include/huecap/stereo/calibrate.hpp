#pragma once
// Stereo calibration from chessboard views (cv::findChessboardCorners, cornerSubPix,
// calibrateCamera per camera, then stereoCalibrate).
#include <optional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "huecap/stereo/rig.hpp"

namespace huecap {

struct ChessboardSpec {
    int columns = 9;        // inner corners along a row
    int rows = 6;           // inner corners along a column
    double square_m = 0.025;
};

// "9x6" -> columns 9, rows 6 (parse_whole_size); "25mm", "2.5cm", "0.025m" -> metres, a bare
// number is mm (parse_length_m). Throw Error with the text and what was expected.
ChessboardSpec parse_board(const std::string& board, const std::string& square);

// Inner corners of the board in one grey image, refined to sub-pixel, or nullopt.
std::optional<std::vector<cv::Point2f>> find_chessboard(const cv::Mat& grey, const ChessboardSpec& board);

struct BoardPair {
    std::vector<cv::Point2f> left, right;  // same corner order in both
};

struct StereoCalibration {
    CalibratedRigModel model;  // model.rms_px is the stereo RMS
    double left_rms_px = 0.0;  // each camera alone (calibrateCamera)
    double right_rms_px = 0.0;
    std::vector<double> pair_rms_px;  // per pair: RMS over both views (stereoCalibrate)
};

// Throws Error with fewer than 3 pairs or when OpenCV's calibration fails.
StereoCalibration calibrate_stereo(const std::vector<BoardPair>& pairs, int width, int height,
                                   const ChessboardSpec& board);

}  // namespace huecap
