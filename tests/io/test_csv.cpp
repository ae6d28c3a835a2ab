// huecap's marker CSV: the documented format read as documented, written and read back
// exactly, and refused with a line number when malformed.
#include <cmath>
#include <random>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/read.hpp"
#include "support/test_support.hpp"

namespace {

using huecap::MarkerSequence;
using huecap::parse_markers_csv;

TEST(MarkersCsv, ReadsTheDocumentedFormat) {
    const std::string text =
        "# made by hand\n"
        "# rate=120\n"
        "frame,time,LFHD_x,LFHD_y,LFHD_z,R_KNEE_x,R_KNEE_y,R_KNEE_z\r\n"
        "10,0,0.1,1.6,0.02,,,\r\n"
        "\n"
        "11, 0.0083 ,0.11,1.61,0.021,0.3,0.5,nan\r\n";
    const MarkerSequence seq = parse_markers_csv(text, "hand.csv");
    ASSERT_EQ(seq.marker_count(), 2);
    EXPECT_EQ(seq.names[0], "LFHD");
    EXPECT_EQ(seq.names[1], "R_KNEE");  // split at the last underscore
    ASSERT_EQ(seq.frame_count(), 2);
    EXPECT_EQ(seq.first_frame, 10);
    EXPECT_DOUBLE_EQ(seq.rate, 120.0);
    EXPECT_FLOAT_EQ(seq.at(1, 0).y(), 1.61f);
    EXPECT_TRUE(seq.is_missing(0, 1));
    EXPECT_TRUE(seq.is_missing(1, 1));  // "nan" in one coordinate
    EXPECT_EQ(seq.source_format, "csv");
    EXPECT_EQ(seq.source_units, "m");
}

TEST(MarkersCsv, RateFromTheTimeColumnAndUnitsSetting) {
    std::string text = "# units=mm\nframe,time,A_x,A_y,A_z\n";
    for (int f = 0; f < 31; ++f)
        text += std::to_string(f + 1) + "," + std::to_string(f * 0.033333) + ",1000,2000," + std::to_string(f) + "\n";
    const MarkerSequence seq = parse_markers_csv(text, "derived.csv");
    EXPECT_DOUBLE_EQ(seq.rate, 30.0);  // 30.0003 from printed times, snapped
    EXPECT_FLOAT_EQ(seq.at(0, 0).x(), 1.0f);
    EXPECT_FLOAT_EQ(seq.at(30, 0).z(), 0.030f);

    // Irregular, not near a whole number: kept as derived.
    const std::string slow = "frame,time,A_x,A_y,A_z\n1,0,1,2,3\n2,0.4,1,2,3\n";
    EXPECT_DOUBLE_EQ(parse_markers_csv(slow, "slow.csv").rate, 2.5);
}

MarkerSequence random_take(int frames, int markers, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-2.0f, 2.0f);
    std::uniform_real_distribution<float> coin(0.0f, 1.0f);
    MarkerSequence seq;
    for (int m = 0; m < markers; ++m) seq.names.push_back("M" + std::to_string(m) + (m % 2 ? ".Lat" : ""));
    seq.rate = 100.0;
    seq.first_frame = 705;
    seq.resize(frames);
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < markers; ++m)
            if (coin(rng) > 0.1f) seq.at(f, m) = Eigen::Vector3f(pos(rng), pos(rng), pos(rng));
    return seq;
}

TEST(MarkersCsv, WriteThenReadIsExactAndKeepsGaps) {
    const MarkerSequence seq = random_take(200, 7, 42);
    const auto dir = huecap::test::scratch_dir("markers_csv_round_trip");
    const auto path = dir / "take.csv";
    huecap::write_markers_csv(seq, path);
    const MarkerSequence back = huecap::read_markers(path);
    ASSERT_EQ(back.names, seq.names);
    EXPECT_EQ(back.first_frame, 705);
    EXPECT_DOUBLE_EQ(back.rate, 100.0);
    ASSERT_EQ(back.frame_count(), seq.frame_count());
    for (int f = 0; f < seq.frame_count(); ++f)
        for (int m = 0; m < seq.marker_count(); ++m) {
            ASSERT_EQ(back.is_missing(f, m), seq.is_missing(f, m));
            if (!seq.is_missing(f, m)) {
                ASSERT_EQ(back.at(f, m), seq.at(f, m)) << "frame " << f << " marker " << m;
            }
        }
    // Only the file itself is left in the folder (written through a temporary name).
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
}

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    try {
        parse_markers_csv(text, "bad.csv");
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const huecap::ParseError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("bad.csv: " + where), std::string::npos) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
    }
}

TEST(MarkersCsv, MalformedFilesGiveTheLineAndWhatWasExpected) {
    expect_error("", "line", "header");
    expect_error("# only comments\n", "line", "header");
    expect_error("time,frame,A_x,A_y,A_z\n", "line 1", "frame,time");
    expect_error("frame,time,A_x,A_y\n", "line 1", "three columns");
    expect_error("frame,time,A_x,A_z,A_y\n", "line 1", "A_y");
    expect_error("frame,time,A_x,B_y,B_z\n", "line 1", "column 4");
    expect_error("# rate=fast\nframe,time,A_x,A_y,A_z\n", "line 1", "rate");
    expect_error("# units=furlong\nframe,time,A_x,A_y,A_z\n", "line 1", "units");
    expect_error("# rate=30\nframe,time,A_x,A_y,A_z\n1,0,1,2,3\n2,0,1,x2,3\n", "line 4", "column 4 (A_y)");
    expect_error("# rate=30\nframe,time,A_x,A_y,A_z\n1,0,1,2,3\n2,0,1,2\n", "line 4", "expected 5 cells");
    expect_error("# rate=30\nframe,time,A_x,A_y,A_z\n1.5,0,1,2,3\n", "line 3", "frame number");
    expect_error("frame,time,A_x,A_y,A_z\n1,,1,2,3\n", "line 1", "rate");  // one untimed row, no rate
}

}  // namespace
