// TRC reader: the real OpenSim and Motek files, and the header and row variants other writers
// produce, checked against expectations computed here independently of the reader.
#include <cmath>
#include <fstream>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/trc.hpp"
#include "support/test_support.hpp"

namespace {

using huecap::MarkerSequence;
using huecap::ParseError;
using huecap::parse_trc;

// Counts from ../shared/data/SOURCES.md.
struct TrcFact {
    const char* file;
    int frames;
    double rate;
    int markers;
    const char* first_name;
};
const TrcFact kFacts[] = {
    {"trc/subject01_walk1.trc", 151, 60.0, 41, "R.ASIS"},
    {"trc/subject01_static.trc", 300, 60.0, 49, "R.ASIS"},
    {"trc/motek_T_pose_cmu41.trc", 89, 30.0, 41, "RFHD"},
};

// A plain, slow reading of a tab-separated TRC body: row r, column c (0-based) as a number, or
// NaN for an empty or absent cell.
std::vector<std::vector<double>> naive_rows(const std::filesystem::path& path, int skip_lines) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::vector<double>> rows;
    for (int i = 0; i < skip_lines; ++i) std::getline(in, line);
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        std::vector<double> row;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, '\t')) row.push_back(cell.empty() ? NAN : std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

TEST(TrcReader, EveryRealFileLoadsWithTheDocumentedCounts) {
    for (const TrcFact& fact : kFacts) {
        SCOPED_TRACE(fact.file);
        HUECAP_REQUIRE_DATA(path, fact.file);
        std::vector<std::string> warnings;
        const MarkerSequence seq = huecap::read_trc(path, &warnings);
        EXPECT_EQ(seq.frame_count(), fact.frames);
        EXPECT_DOUBLE_EQ(seq.rate, fact.rate);
        EXPECT_EQ(seq.marker_count(), fact.markers);
        EXPECT_EQ(seq.names.front(), fact.first_name);
        EXPECT_EQ(seq.first_frame, 1);
        EXPECT_EQ(seq.source_units, "mm");
        EXPECT_EQ(seq.source_up_axis, "Y");
        EXPECT_TRUE(warnings.empty()) << warnings.front();
        // The dispatcher gives the same.
        EXPECT_EQ(huecap::read_markers(path).positions.size(), seq.positions.size());
    }
}

TEST(TrcReader, RealFilePositionsMatchAPlainReadingInMetres) {
    for (const TrcFact& fact : kFacts) {
        SCOPED_TRACE(fact.file);
        HUECAP_REQUIRE_DATA(path, fact.file);
        const MarkerSequence seq = huecap::read_trc(path);
        const auto rows = naive_rows(path, 5);
        ASSERT_EQ(static_cast<int>(rows.size()), seq.frame_count());
        int compared = 0;
        for (int f = 0; f < seq.frame_count(); ++f) {
            EXPECT_EQ(static_cast<int>(rows[f][0]), seq.first_frame + f);
            for (int m = 0; m < seq.marker_count(); ++m)
                for (int k = 0; k < 3; ++k) {
                    const std::size_t c = 2 + 3 * m + k;
                    const double expected = c < rows[f].size() ? rows[f][c] / 1000.0 : NAN;
                    if (std::isnan(expected)) {
                        EXPECT_TRUE(seq.is_missing(f, m));
                        continue;
                    }
                    ASSERT_NEAR(seq.at(f, m)[k], expected, 1e-6 * std::abs(expected) + 1e-9);
                    ++compared;
                }
        }
        EXPECT_EQ(compared, fact.frames * fact.markers * 3);  // these files have no gaps
    }
}

const char* kHeader =
    "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";

TEST(TrcReader, BlankCellsAreMissingAndFirstFrameComesFromTheRows) {
    const std::string text = std::string(kHeader) +
                             "100\t100\t3\t2\tmm\t100\t1\t3\n"
                             "Frame#\tTime\tA\t\t\tB\t\t\n"
                             "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n"
                             "7\t0.00\t1\t2\t3\t4\t5\t6\n"
                             "8\t0.01\t\t\t\t4\t5\t6\n"
                             "9\t0.02\t1\t\t3\t4\t5\n";  // y of A empty, row ends early
    const MarkerSequence seq = parse_trc(text, "small.trc");
    ASSERT_EQ(seq.frame_count(), 3);
    EXPECT_EQ(seq.first_frame, 7);
    EXPECT_DOUBLE_EQ(seq.rate, 100.0);
    EXPECT_FLOAT_EQ(seq.at(0, 1).z(), 0.006f);
    EXPECT_TRUE(seq.is_missing(1, 0));
    EXPECT_FALSE(seq.is_missing(1, 1));
    EXPECT_TRUE(seq.is_missing(2, 0));  // one empty coordinate makes the marker missing
    EXPECT_TRUE(std::isnan(seq.at(2, 0).x()));  // in all three coordinates
    EXPECT_TRUE(seq.is_missing(2, 1));  // z absent: the row stops early
    EXPECT_EQ(seq.missing_count(0), 2);
}

TEST(TrcReader, SpacesCrlfAndOtherUnits) {
    const std::string text =
        "PathFileType 4 (X/Y/Z) spaces.trc\r\n"
        "DataRate CameraRate NumFrames NumMarkers Units\r\n"
        "50 50 2 2 cm\r\n"
        "Frame# Time Left Right\r\n"
        "X1 Y1 Z1 X2 Y2 Z2\r\n"
        "1 0 10 20 30 -1 -2 -3\r\n"
        "2 0.02 11 21 31 +1.5 .5 -0.25\r\n";
    const MarkerSequence seq = parse_trc(text, "spaces.trc");
    ASSERT_EQ(seq.marker_count(), 2);
    EXPECT_EQ(seq.names[1], "Right");
    ASSERT_EQ(seq.frame_count(), 2);
    EXPECT_EQ(seq.source_units, "cm");
    EXPECT_FLOAT_EQ(seq.at(0, 0).y(), 0.20f);
    EXPECT_FLOAT_EQ(seq.at(1, 1).x(), 0.015f);
    EXPECT_FLOAT_EQ(seq.at(1, 1).y(), 0.005f);

    std::string metres = text;
    metres.replace(metres.find(" cm"), 3, " m");
    EXPECT_FLOAT_EQ(parse_trc(metres, "m.trc").at(0, 0).y(), 20.0f);
}

TEST(TrcReader, TrustsTheNamesOverNumMarkersAndSaysSo) {
    const std::string text = std::string(kHeader) +
                             "30\t30\t1\t5\tmm\t30\t1\t1\n"
                             "Frame#\tTime\tA\t\t\tB\t\t\n"
                             "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                             "1\t0\t1\t2\t3\t4\t5\t6\t\n";
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "count.trc", &warnings);
    EXPECT_EQ(seq.marker_count(), 2);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("NumMarkers 5"), std::string::npos) << warnings[0];
}

TEST(TrcReader, CoordinateLabelsBeyondTheNamesBecomeUnnamedMarkers) {
    const std::string text = std::string(kHeader) +
                             "30\t30\t1\t2\tmm\t30\t1\t1\n"
                             "Frame#\tTime\tA\t\t\n"
                             "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                             "1\t0\t1\t2\t3\t4\t5\t6\n";
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "labels.trc", &warnings);
    ASSERT_EQ(seq.marker_count(), 2);
    EXPECT_EQ(seq.names[1], "unnamed_2");
    EXPECT_FLOAT_EQ(seq.at(0, 1).x(), 0.004f);
    EXPECT_FALSE(warnings.empty());
}

// OpenSim pipeline files pad the header values with spaces and separate them with runs of tabs;
// every padding reads as the plain header does.
TEST(TrcReader, HeaderValuesPaddedAndSeparatedByTabRunsMatchTheirKeys) {
    const std::string body = "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
                             "1\t0.00\t1\t2\t3\t4\t5\t6\n2\t0.01\t7\t8\t9\t10\t11\t12\n";
    const std::vector<std::string> values = {"100.0", "100.0", "2", "2", "mm", "100.0", "1", "2"};
    const MarkerSequence clean = parse_trc(std::string(kHeader) + "100\t100\t2\t2\tmm\t100\t1\t2\n" + body, "clean.trc");
    int variants = 0;
    for (int tabs = 1; tabs <= 3; ++tabs)
        for (int spaces = 0; spaces <= 5; spaces += 1) {
            std::string line;
            for (std::size_t i = 0; i < values.size(); ++i)
                line += std::string(i ? tabs : 0, '\t') + std::string(spaces + static_cast<int>(i % 3), ' ') + values[i];
            line += std::string(tabs, '\t') + "\n";
            std::vector<std::string> warnings;
            const MarkerSequence seq = parse_trc(std::string(kHeader) + line + body, "padded.trc", &warnings);
            EXPECT_TRUE(warnings.empty()) << line << warnings.front();
            EXPECT_DOUBLE_EQ(seq.rate, 100.0) << line;
            ASSERT_EQ(seq.frame_count(), clean.frame_count()) << line;
            EXPECT_EQ(seq.names, clean.names);
            EXPECT_EQ(seq.source_units, "mm");
            for (std::size_t k = 0; k < seq.positions.size(); ++k) EXPECT_EQ(seq.positions[k], clean.positions[k]);
            ++variants;
        }
    EXPECT_EQ(variants, 18);
}

// An EVaRT-style export: NumMarkers 66, a names line naming 33, CRLF, rows with a column for
// each of the 66 (mostly blank). Every value is kept; the markers without names get names.
TEST(TrcReader, NumMarkersBeyondTheNamesLineKeepsEveryColumnOfTheRows) {
    const int named = 33, held = 66, frames = 4;
    std::string text = "PathFileType\t4\t(X/Y/Z)\tevart.trc\r\n"
                       "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n"
                       "60\t60\t" + std::to_string(frames) + "\t" + std::to_string(held) + "\tmm\t60\t1\t4\r\nFrame#\tTime";
    for (int m = 0; m < named; ++m) text += "\tM" + std::to_string(m + 1) + "\t\t";
    text += "\r\n\t";
    for (int m = 0; m < named; ++m)
        for (const char* axis : {"X", "Y", "Z"}) text += "\t" + std::string(axis) + std::to_string(m + 1);
    text += "\r\n\r\n";
    // Marker m holds a value in frame f when (m + f) % 5 == 0, else its cells are blank.
    auto value = [](int f, int m, int k) { return 1000.0 * f + 10.0 * m + k; };
    for (int f = 0; f < frames; ++f) {
        text += std::to_string(f + 1) + "\t" + std::to_string(f / 60.0);
        for (int m = 0; m < held; ++m)
            for (int k = 0; k < 3; ++k) {
                text += "\t";
                if ((m + f) % 5 == 0) text += std::to_string(value(f, m, k));
            }
        text += "\r\n";
    }
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "evart.trc", &warnings);
    ASSERT_EQ(seq.marker_count(), held);
    ASSERT_EQ(seq.frame_count(), frames);
    EXPECT_EQ(seq.names[named - 1], "M33");
    EXPECT_EQ(seq.names[named], "unnamed_34");
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < held; ++m) {
            if ((m + f) % 5 != 0) {
                EXPECT_TRUE(seq.is_missing(f, m)) << f << " " << m;
                continue;
            }
            for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(seq.at(f, m)[k], static_cast<float>(value(f, m, k) / 1000.0));
        }
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings[0].find("values for 66 markers"), std::string::npos) << warnings[0];
}

// A value past the named columns is a marker of its own, said in a note, never dropped unsaid.
TEST(TrcReader, AValueBeyondTheNamedColumnsIsAnUnnamedMarkerWithANote) {
    const std::string text = std::string(kHeader) + "30\t30\t1\t1\tmm\t30\t1\t1\nFrame#\tTime\tA\t\t\n"
                             "\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\t4\t5\t6\t\t\n";
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "extra.trc", &warnings);
    ASSERT_EQ(seq.marker_count(), 2);
    EXPECT_EQ(seq.names[1], "unnamed_2");
    EXPECT_FLOAT_EQ(seq.at(0, 1).z(), 0.006f);
    ASSERT_GE(warnings.size(), 1u);
}

// Frame# and Time are checked: an empty frame cell is the next frame, "3.0" is 3, and a Time
// column at another rate than DataRate is said.
TEST(TrcReader, FrameAndTimeColumnsAreCheckedNotTrusted) {
    const std::string text = std::string(kHeader) + "100\t100\t3\t1\tmm\t100\t1\t3\nFrame#\tTime\tA\t\t\n"
                             "\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n\t0.1\t1\t2\t3\n3.0\t0.2\t1\t2\t3\n";
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "frames.trc", &warnings);
    EXPECT_EQ(seq.frame_count(), 3);
    EXPECT_DOUBLE_EQ(seq.rate, 100.0);
    std::string all;
    for (const auto& w : warnings) all += w + "\n";
    EXPECT_NE(all.find("no frame number"), std::string::npos) << all;
    EXPECT_NE(all.find("Time column steps at 10"), std::string::npos) << all;
    EXPECT_EQ(all.find("follows frame"), std::string::npos) << all;  // 3.0 follows the blank (2)
}

TEST(TrcReader, RepeatedNamesAreMadeUnique) {
    const std::string text = std::string(kHeader) +
                             "30\t30\t1\t2\tmm\t30\t1\t1\n"
                             "Frame#\tTime\tA\t\t\tA\t\t\n"
                             "1\t0\t1\t2\t3\t4\t5\t6\n";
    std::vector<std::string> warnings;
    const MarkerSequence seq = parse_trc(text, "repeat.trc", &warnings);
    EXPECT_EQ(seq.names[0], "A");
    EXPECT_EQ(seq.names[1], "A_2");
    EXPECT_EQ(warnings.size(), 1u);
}

TEST(TrcWriter, RealFileWrittenAndReadBackIsExactWithGapsKept) {
    HUECAP_REQUIRE_DATA(path, "trc/subject01_walk1.trc");
    MarkerSequence seq = huecap::read_trc(path);
    for (int f = 10; f < 40; ++f) seq.at(f, 3) = huecap::missing_position();  // a gap
    seq.first_frame = 148;
    const auto dir = huecap::test::scratch_dir("trc_writer");
    huecap::write_trc(seq, dir / "walk.trc");
    std::vector<std::string> warnings;
    const MarkerSequence back = huecap::read_trc(dir / "walk.trc", &warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(back.names, seq.names);
    EXPECT_EQ(back.first_frame, 148);
    EXPECT_DOUBLE_EQ(back.rate, 60.0);
    EXPECT_EQ(back.source_units, "mm");
    ASSERT_EQ(back.frame_count(), seq.frame_count());
    for (int f = 0; f < seq.frame_count(); ++f)
        for (int m = 0; m < seq.marker_count(); ++m) {
            ASSERT_EQ(back.is_missing(f, m), seq.is_missing(f, m));
            if (!seq.is_missing(f, m)) {
                ASSERT_EQ(back.at(f, m), seq.at(f, m)) << f << " " << m;
            }
        }
    EXPECT_EQ(back.missing_count(3), 30);
    // Metre sources stay in metres.
    seq.source_units = "m";
    huecap::write_trc(seq, dir / "walk_m.trc");
    const MarkerSequence metres = huecap::read_trc(dir / "walk_m.trc");
    EXPECT_EQ(metres.source_units, "m");
    EXPECT_EQ(metres.at(0, 0), seq.at(0, 0));
}

// The error names the file and the line.
void expect_parse_error(const std::string& text, const std::string& where, const std::string& what) {
    try {
        parse_trc(text, "bad.trc");
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const ParseError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("bad.trc: " + where), std::string::npos) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
    }
}

TEST(TrcReader, MalformedFilesGiveTheLineAndWhatWasExpected) {
    const std::string good_head = std::string(kHeader) + "30\t30\t2\t1\tmm\t30\t1\t2\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n";
    expect_parse_error("", "line 1", "PathFileType");
    expect_parse_error("Hello\tworld\n", "line 1", "PathFileType");
    expect_parse_error("PathFileType\t4\n", "line 2", "header keys");
    expect_parse_error(std::string(kHeader) + "30\t30\t2\t1\tinches\n", "line 3", "Units");
    expect_parse_error(std::string(kHeader) + "fast\t30\t2\t1\tmm\n", "line 3", "DataRate");
    expect_parse_error(std::string(kHeader) + "30\t30\t2\t1\tmm\nTime\tA\n", "line 4", "Frame#");
    expect_parse_error(good_head + "1\t0\t1\t2\t3\n2\t0.03\t1\tabc\t3\n", "line 7", "column 4 (A Y)");
    expect_parse_error(good_head + "1\t0\t1\t2\t3\n", "line", "NumFrames 2");  // truncated
    expect_parse_error(good_head + "1\t0\t1\t2\t3\nx\t0.03\t1\t2\t3\n", "line 7", "frame number");
    expect_parse_error(good_head + "1\t0\t1\t2\t3\n2\t0.03\t1\t2", "line 7", "truncated");
    expect_parse_error(std::string(kHeader) + "30\t30\t2\t1\tmm\nFrame#\tTime\n1\t0\n", "line 4", "marker name");
}

TEST(TrcReader, EveryPrefixOfARealFileFailsCleanlyOrParses) {
    HUECAP_REQUIRE_DATA(path, "trc/motek_T_pose_cmu41.trc");
    const std::string text = huecap::read_file(path);
    int parsed = 0;
    for (std::size_t cut = 0; cut < text.size(); cut += cut < 3000 ? 7 : 2311) {
        try {
            parse_trc(std::string_view(text).substr(0, cut), "cut.trc");
            ++parsed;
        } catch (const ParseError& e) {
            EXPECT_NE(std::string(e.what()).find("cut.trc: line "), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(parsed, 0);  // NumFrames 89: every cut before the last row is caught
}

TEST(TrcReader, MissingFileIsAnErrorNamingIt) {
    try {
        huecap::read_trc("/nonexistent/take.trc");
        FAIL();
    } catch (const huecap::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/take.trc"), std::string::npos);
    }
}

}  // namespace
