// Stereo calibration on OpenCV's classic 13 chessboard pairs, and the inputs' parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "huecap/error.hpp"
#include "huecap/stereo/calibrate.hpp"
#include "huecap/stereo/frame_source.hpp"
#include "huecap/stereo/triangulate.hpp"
#include "support/test_support.hpp"

using namespace huecap;

TEST(Calibrate, ParsesBoardAndSquare) {
    const ChessboardSpec s = parse_board("9x6", "25mm");
    EXPECT_EQ(s.columns, 9);
    EXPECT_EQ(s.rows, 6);
    EXPECT_DOUBLE_EQ(s.square_m, 0.025);
    EXPECT_DOUBLE_EQ(parse_board("7X5", "2.5cm").square_m, 0.025);
    EXPECT_DOUBLE_EQ(parse_board("7x5", "0.03m").square_m, 0.03);
    EXPECT_DOUBLE_EQ(parse_board("7x5", "30").square_m, 0.03);
    EXPECT_THROW(parse_board("9by6", "25mm"), Error);
    EXPECT_THROW(parse_board("9x", "25mm"), Error);
    EXPECT_THROW(parse_board("1x6", "25mm"), Error);
    EXPECT_THROW(parse_board("9x6", "-25mm"), Error);
    EXPECT_THROW(parse_board("9x6", "25 furlongs"), Error);
}

TEST(Calibrate, OpenCvStereoChessboardAllPairs) {
    HUECAP_REQUIRE_DATA(dir, "calib/opencv_stereo_chessboard");
    const auto left_files = list_images((dir / "left*.jpg").string());
    const auto right_files = list_images((dir / "right*.jpg").string());
    ASSERT_EQ(left_files.size(), 13u);
    ASSERT_EQ(right_files.size(), 13u);
    EXPECT_EQ(left_files.back().filename(), "left14.jpg");  // natural order
    const ChessboardSpec board = parse_board("9x6", "1m");  // lengths in squares
    std::vector<BoardPair> pairs;
    int width = 0, height = 0;
    for (std::size_t i = 0; i < left_files.size(); ++i) {
        const cv::Mat l = cv::imread(left_files[i].string(), cv::IMREAD_GRAYSCALE);
        const cv::Mat r = cv::imread(right_files[i].string(), cv::IMREAD_GRAYSCALE);
        width = l.cols;
        height = l.rows;
        const auto cl = find_chessboard(l, board), cr = find_chessboard(r, board);
        ASSERT_TRUE(cl && cr) << "board not found in pair " << left_files[i];
        pairs.push_back({*cl, *cr});
    }
    const StereoCalibration cal = calibrate_stereo(pairs, width, height, board);
    std::printf("stereo RMS %.3f px (left %.3f, right %.3f), baseline %.3f squares, fx %.1f px\n",
                cal.model.rms_px, cal.left_rms_px, cal.right_rms_px, cal.model.T.norm(), cal.model.left.K(0, 0));
    EXPECT_GE(cal.model.rms_px, 0.35);
    EXPECT_LE(cal.model.rms_px, 0.55);
    EXPECT_NEAR(cal.model.T.norm(), 3.3, 0.15);
    EXPECT_LT(cal.model.T.x(), 0);  // the right camera is to the right of the left one
    ASSERT_EQ(cal.pair_rms_px.size(), 13u);
    for (double e : cal.pair_rms_px) {
        EXPECT_GT(e, 0.0);
        EXPECT_LT(e, 1.5);
    }
    // The calibration must rectify: a board corner seen in both views lands on one row, and
    // neighbouring corners lie one square apart in 3-D. A few corners that cornerSubPix placed
    // badly (in left02/right02 and left05/right05) are allowed for by looking at the bulk, not the worst.
    const StereoRig rig = StereoRig::calibrated(cal.model);
    std::vector<double> rows, spacing;
    for (const BoardPair& p : pairs) {
        std::vector<Eigen::Vector3d> pts;
        for (std::size_t k = 0; k < p.left.size(); ++k) {
            const StereoPoint s = triangulate(rig, {p.left[k].x, p.left[k].y}, {p.right[k].x, p.right[k].y});
            rows.push_back(std::abs(s.row_mismatch_px));
            pts.push_back(s.rig);
        }
        for (int r = 0; r < board.rows; ++r)
            for (int c = 0; c + 1 < board.columns; ++c)
                spacing.push_back(std::abs((pts[static_cast<std::size_t>(r * board.columns + c + 1)] -
                                            pts[static_cast<std::size_t>(r * board.columns + c)]).norm() - 1.0));
    }
    auto quantile = [](std::vector<double> v, double q) {
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    };
    double mean_row = 0;
    for (double r : rows) mean_row += r / static_cast<double>(rows.size());
    std::printf("rectified row mismatch mean %.3f px, 98%% under %.2f px; square size error median %.4f, 95%% under %.3f squares\n",
                mean_row, quantile(rows, 0.98), quantile(spacing, 0.5), quantile(spacing, 0.95));
    EXPECT_LT(mean_row, 0.25);
    EXPECT_LT(quantile(rows, 0.98), 1.0);
    EXPECT_LT(quantile(spacing, 0.5), 0.01);
    EXPECT_LT(quantile(spacing, 0.95), 0.04);
}

TEST(Calibrate, TooFewPairsIsAnError) {
    EXPECT_THROW(calibrate_stereo({}, 640, 480, ChessboardSpec{}), Error);
}

TEST(FrameSource, ListsAndRejects) {
    const auto dir = test::scratch_dir("frame_source_list");
    EXPECT_THROW(list_images(dir.string()), Error);  // empty folder
    EXPECT_THROW(list_images((dir / "*.png").string()), Error);
    EXPECT_THROW(open_frame_source((dir / "missing.mp4").string()), Error);
    const cv::Mat grey(4, 6, CV_8UC1, cv::Scalar(77));
    for (const char* name : {"f10.png", "f2.png", "f1.png"}) cv::imwrite((dir / name).string(), grey);
    const auto files = list_images(dir.string());
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[0].filename(), "f1.png");
    EXPECT_EQ(files[1].filename(), "f2.png");
    EXPECT_EQ(files[2].filename(), "f10.png");
    auto source = open_frame_source((dir / "f*.png").string());
    EXPECT_EQ(source->frame_count(), 3);
    cv::Mat frame;
    int n = 0;
    while (source->read(frame)) {
        EXPECT_EQ(frame.type(), CV_8UC3);
        EXPECT_EQ(frame.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
        ++n;
    }
    EXPECT_EQ(n, 3);
    EXPECT_EQ(source->last_frame_name(), "f10.png");
}
