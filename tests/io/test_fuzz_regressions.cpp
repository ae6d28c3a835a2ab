// Inputs the fuzz targets (tests/fuzz/) found breaking the readers' contract, kept here so the
// normal test run (and its AddressSanitizer + UndefinedBehaviorSanitizer pass) replays them:
// each is now read or refused with a ParseError that says where and what.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "huecap/error.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/c3d.hpp"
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

// A C3D file of parameter records and no frames, Intel, built by hand: the last record's
// pointer is 0, so its data may run to the end of the file (past what an i16 pointer reaches).
std::string c3d_record(int id, const std::string& name, const std::string& body, bool last = false) {
    const int pointer = last ? 0 : static_cast<int>(2 + body.size());
    std::string r{static_cast<char>(name.size()), static_cast<char>(id)};
    return r + name + static_cast<char>(pointer & 0xff) + static_cast<char>((pointer >> 8) & 0xff) + body;
}
// A type -1 parameter body: strings of dims[0] characters, `chars` holding them all.
std::string c3d_strings(const std::vector<int>& dims, const std::string& chars) {
    std::string body{static_cast<char>(-1), static_cast<char>(dims.size())};
    for (int d : dims) body += static_cast<char>(d);
    return body + chars + '\0';
}
std::string c3d_int(int value) {
    return std::string{2, 0, static_cast<char>(value & 0xff), static_cast<char>((value >> 8) & 0xff), 0};
}
std::string c3d_file(const std::string& records, int points) {
    const std::size_t blocks = (4 + records.size() + 2 + 511) / 512;
    std::string header(512, '\0');
    header[0] = 2;
    header[1] = 0x50;
    header[2] = static_cast<char>(points & 0xff);
    header[3] = static_cast<char>(points >> 8);
    header[6] = 1;  // first frame 1, last frame 0: no frames
    const unsigned char minus_one[4] = {0x00, 0x00, 0x80, 0xbf}, hundred[4] = {0x00, 0x00, 0xc8, 0x42};
    header.replace(12, 4, reinterpret_cast<const char*>(minus_one), 4);  // float storage
    header[16] = static_cast<char>((2 + blocks) & 0xff);
    header[17] = static_cast<char>((2 + blocks) >> 8);
    header.replace(20, 4, reinterpret_cast<const char*>(hundred), 4);
    std::string section{1, 0x50, static_cast<char>(blocks < 256 ? blocks : 0), 84};
    section += records + std::string(2, '\0');
    section.resize(blocks * 512, '\0');
    return header + section;
}
std::string c3d_group(int id, const std::string& name) { return c3d_record(-id, name, std::string(1, '\0')); }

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

// fuzz_c3d (and reading the code it pointed at): the label rules compared every label with
// every subject prefix, looked LABELS2, LABELS3 ... up one by one, and every TYPE_GROUPS list
// likewise, each lookup a walk over all parameters. Each file below took the old reader from
// minutes to hours; read now in well under a second.
TEST(FuzzRegressions, C3dWithThousandsOfPrefixesForThousandsOfLabelsReadsQuickly) {
    std::string labels, prefixes;
    for (int i = 0; i < 60000; ++i) labels += std::string("B") + static_cast<char>('A' + i % 26);
    for (int i = 0; i < 250 * 250 * 8; ++i) prefixes += static_cast<char>('a' + i % 26);  // none matches
    std::string records = c3d_group(1, "POINT") + c3d_group(2, "SUBJECTS") + c3d_record(1, "USED", c3d_int(60000 - 65536));
    for (int part = 0; part < 4; ++part)
        records += c3d_record(1, part == 0 ? "LABELS" : "LABELS" + std::to_string(part + 1),
                              c3d_strings({2, 250, 60}, labels.substr(30000 * part, 30000)));
    records += c3d_record(2, "LABEL_PREFIXES", c3d_strings({1, 250, 250, 8}, prefixes), true);
    const MarkerSequence m = read_c3d_bytes(c3d_file(records, 60000), "prefixes.c3d");
    ASSERT_EQ(m.marker_count(), 60000);
    EXPECT_EQ(m.names[0], "BA");
    EXPECT_EQ(m.names[26], "BA_2");
}

TEST(FuzzRegressions, C3dWithAHundredThousandLabelPartsReadsQuickly) {
    std::string records = c3d_group(1, "POINT") + c3d_record(1, "USED", c3d_int(3));
    for (int part = 1; part <= 100000; ++part)
        records += c3d_record(1, part == 1 ? "LABELS" : "LABELS" + std::to_string(part),
                              c3d_strings({1, 1}, std::string(1, static_cast<char>('a' + part % 26))));
    const MarkerSequence m = read_c3d_bytes(c3d_file(records, 3), "parts.c3d");
    EXPECT_EQ(m.names, (std::vector<std::string>{"b", "c", "d"}));
}

TEST(FuzzRegressions, C3dWithAQuarterMillionTypeGroupsReadsQuickly) {
    std::string lists;  // "L000000", "L000001", ... (any case: names are case-insensitive)
    for (int i = 0; i < 250 * 250 * 4; ++i) lists += "l" + std::to_string(1000000 + i).substr(1);
    std::string records = c3d_group(1, "POINT") + c3d_record(1, "USED", c3d_int(2)) +
                          c3d_record(1, "LABELS", c3d_strings({1, 2}, "AK"));
    for (int i = 0; i < 50000; ++i) records += c3d_record(1, "P" + std::to_string(i), c3d_int(i));
    records += c3d_record(1, "L012345", c3d_strings({1, 1}, "K"));  // one of the lists: K is a model output
    records += c3d_record(1, "TYPE_GROUPS", c3d_strings({7, 250, 250, 4}, lists), true);
    const MarkerSequence m = read_c3d_bytes(c3d_file(records, 2), "groups.c3d");
    EXPECT_EQ(m.names, (std::vector<std::string>{"A"}));
}

// Repeated marker names were renamed by trying _2, _3 ... afresh for every repeat: a 120 kB
// TRC naming one marker 30000 times took 80 s. Same rule in the CSV reader.
TEST(FuzzRegressions, ThirtyThousandRepeatsOfOneNameAreRenamedQuickly) {
    std::string names, columns;
    for (int i = 0; i < 30000; ++i) {
        names += "\tA\t\t";
        columns += ",A_x,A_y,A_z";
    }
    const MarkerSequence trc = parse_trc(kTrcHead + "60\t60\t1\t30000\tmm\nFrame#\tTime" + names + "\n1\t0\n", "repeats.trc");
    ASSERT_EQ(trc.marker_count(), 30000);
    EXPECT_EQ(trc.names[1], "A_2");
    EXPECT_EQ(trc.names[29999], "A_30000");
    const MarkerSequence csv = parse_markers_csv("# rate=60\nframe,time" + columns + "\n", "repeats.csv");
    ASSERT_EQ(csv.marker_count(), 30000);
    EXPECT_EQ(csv.names[29999], "A_30000");
}

// A joint name of a megabyte was copied into the context of every OFFSET read inside it: a
// 2 MB file took over 100 s. Names are at most 1024 characters now.
TEST(FuzzRegressions, BvhJointNameOfAMegabyteIsRefused) {
    std::string text = "HIERARCHY\nROOT " + std::string(1000000, 'a') + "\n{\n";
    for (int i = 0; i < 80000; ++i) text += "OFFSET 0 0 0\n";
    text += "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n";
    const std::string message = bvh_error(text);
    EXPECT_NE(message.find("found.bvh: line 2: expected a joint name of at most 1024 characters, found 1000000"),
              std::string::npos) << message.substr(0, 200);
    EXPECT_EQ(parse_bvh("HIERARCHY\nROOT " + std::string(1024, 'a') + "\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n",
                        "ok.bvh").skeleton.joints[0].name.size(), 1024u);
}

// fuzz_bvh: 'Frames: 888...8' (101 digits) is a whole number, and its error message cast it
// to long long: undefined behaviour for a value beyond that type's range.
TEST(FuzzRegressions, BvhFrameCountBeyondEveryIntegerTypeIsRefusedWithoutOverflow) {
    const std::string text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: " +
                             std::string(101, '8') + "\nFrame Time: 0.1\n5\n";
    const std::string message = bvh_error(text);
    EXPECT_NE(message.find("found.bvh: line 8: 'Frames: 8.88"), std::string::npos) << message;
    EXPECT_NE(message.find("e+100' but only 3 bytes of motion follow"), std::string::npos) << message;
    EXPECT_NE(bvh_error("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 15000\nFrame Time: 0.1\n5\n")
                  .find("'Frames: 15000' but only"),
              std::string::npos);
}
