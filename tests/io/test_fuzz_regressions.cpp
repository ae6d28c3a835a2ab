// Inputs the fuzz targets (tests/fuzz/) found breaking the readers' contract, kept here so the
// normal test run (and its AddressSanitizer + UndefinedBehaviorSanitizer pass) replays them:
// each is now read or refused with a ParseError that says where and what.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "huecap/error.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/trc.hpp"

using namespace huecap;

namespace {

template <class Read>
std::string parse_error_of(Read&& read) {
    try {
        read();
    } catch (const ParseError& e) {
        return e.what();
    }
    return "no error";
}

std::string csv_error(const std::string& text) {
    return parse_error_of([&] { parse_markers_csv(text, "found.csv"); });
}
std::string trc_error(const std::string& text) {
    return parse_error_of([&] { parse_trc(text, "found.trc"); });
}
std::string bvh_error(const std::string& text) {
    return parse_error_of([&] { parse_bvh(text, "found.bvh"); });
}

const std::string kTrcHead =
    "PathFileType\t4\t(X/Y/Z)\tfound.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n";

}  // namespace

// fuzz_csv: a coordinate of 3.4e99 m became an infinite float position.
TEST(FuzzRegressions, CsvCoordinateBeyondFloatRangeIsRefused) {
    const std::string head = "# rate=100\nframe,time,A_x,A_y,A_z\n1,0,1,2,3\n";
    const std::string message = csv_error(head + "2,0.01,+.5,-2e-3,3.4e99\n");
    EXPECT_NE(message.find("found.csv: line 4: column 5 (A_z)"), std::string::npos) << message;
    EXPECT_NE(message.find("within float range"), std::string::npos) << message;
    EXPECT_NE(csv_error(head + "2,0.01,3.5e38,0,0\n").find("column 3 (A_x)"), std::string::npos);
    // The limit is on metres: the largest float still reads, and millimetres may go 1000 times further.
    EXPECT_FLOAT_EQ(parse_markers_csv(head + "2,0.01,3e38,0,0\n", "ok.csv").at(1, 0).x(), 3e38f);
    EXPECT_FLOAT_EQ(parse_markers_csv("# units=mm\n" + head + "2,0.01,3.5e38,0,0\n", "ok.csv").at(1, 0).x(), 3.5e35f);
}

// The same through the TRC reader, which shares the cell reading.
TEST(FuzzRegressions, TrcCoordinateBeyondFloatRangeIsRefused) {
    const std::string text = kTrcHead + "60\t60\t2\t1\tm\nFrame#\tTime\tA\n\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.0167\t1\t-1e300\t3\n";
    const std::string message = trc_error(text);
    EXPECT_NE(message.find("found.trc: line 7: column 4 (A Y)"), std::string::npos) << message;
    EXPECT_NE(message.find("within float range"), std::string::npos) << message;
}

// A rate derived from times 1e-320 s apart was infinite; times 1e308 s either side of zero
// gave a span that overflowed and a rate of 0. Neither is a rate: without '# rate=' or
// DataRate the file is refused.
TEST(FuzzRegressions, TimeColumnsGivingNoFiniteRateAreRefused) {
    const std::string header = "frame,time,A_x,A_y,A_z\n";
    EXPECT_NE(csv_error(header + "1,0,1,2,3\n2,1e-320,1,2,3\n").find("frame rate"), std::string::npos);
    EXPECT_NE(csv_error(header + "1,-1e308,1,2,3\n2,1e308,1,2,3\n").find("frame rate"), std::string::npos);
    const std::string trc = kTrcHead + "\t\t2\t1\tmm\nFrame#\tTime\tA\n1\t0\t1\t2\t3\n2\t1e-320\t1\t2\t3\n";
    EXPECT_NE(trc_error(trc).find("found.trc: line 3: expected a positive DataRate"), std::string::npos) << trc_error(trc);
    // Times a normal interval apart still give the rate.
    EXPECT_DOUBLE_EQ(parse_markers_csv(header + "1,0,1,2,3\n2,0.008,1,2,3\n", "ok.csv").rate, 125.0);
}

// fuzz_bvh: 'Frame Time: 1e-320' is positive and finite, its rate (1 / frame time) is not.
TEST(FuzzRegressions, BvhFrameTimeWithAnInfiniteRateIsRefused) {
    const std::string head = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\n";
    const std::string message = bvh_error(head + "Frame Time: 1e-320\n5\n");
    EXPECT_NE(message.find("found.bvh: line 9: expected a positive 'Frame Time:'"), std::string::npos) << message;
    EXPECT_DOUBLE_EQ(parse_bvh(head + "Frame Time: 0.5\n5\n", "ok.bvh").rate, 2.0);
}

// A 71 kB file: one channel drives 3000 channel-less joints over 15000 frames, and the clip
// (every joint in every frame) asked for 2.5 GB.
TEST(FuzzRegressions, BvhWithMoreJointPosesThanBytesIsRefusedBeforeAllocating) {
    std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
    for (int j = 0; j < 3000; ++j) text += "JOINT j" + std::to_string(j) + "{}\n";
    text += "}\nMOTION\nFrames: 15000\nFrame Time: 0.01\n";
    for (int f = 0; f < 15000; ++f) text += "1\n";
    const std::string message = bvh_error(text);
    EXPECT_NE(message.find("found.bvh: line 3008: 'Frames: 15000' of 3001 joints"), std::string::npos) << message;
    // Channel-less joints in a file of ordinary proportions still read.
    const Clip clip = parse_bvh(
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT a\n{\nOFFSET 0 1 0\n"
        "CHANNELS 0\n}\nJOINT b\n{\nOFFSET 1 0 0\nCHANNELS 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0\n1 2 3\n",
        "ok.bvh");
    EXPECT_EQ(clip.frame_count(), 2);
    EXPECT_EQ(clip.translation(1, 0), Eigen::Vector3d(1, 2, 3));
}
