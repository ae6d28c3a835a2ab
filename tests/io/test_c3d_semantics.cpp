// What the C3D reader makes of each parameter, on small files built byte by byte: the same
// samples in every processor format and storage, residual words, labels and their prefixes,
// non-marker points, defaults and the frame numbering of long takes.
#include <gtest/gtest.h>

#include <cmath>

#include "huecap/error.hpp"
#include "huecap/io/c3d.hpp"
#include "test_c3d_builder.hpp"

using namespace huecap;
using huecap::test::C3dBuilder;
using huecap::test::C3dSample;
using c3d::Processor;

namespace {

// Sample values are multiples of 0.5 so integer storage with scale 0.5 holds them exactly.
C3dSample sample(int frame, int point) {
    return {100.5f + 10 * point + frame, 200.0f + point, 1000.5f + 0.5f * frame, 0x0203};
}

C3dBuilder file_with(const std::vector<std::string>& labels, int frames, Processor p = Processor::intel,
                     float scale = -1.0f) {
    C3dBuilder b;
    b.processor = p;
    b.scale = scale;
    for (int f = 0; f < frames; ++f) {
        b.frames.emplace_back();
        for (std::size_t k = 0; k < labels.size(); ++k) b.frames.back().push_back(sample(f, static_cast<int>(k)));
    }
    b.add_int("POINT", "USED", static_cast<int>(labels.size()));
    b.add_float("POINT", "SCALE", scale);
    b.add_float("POINT", "RATE", 100);
    b.add_strings("POINT", "LABELS", labels);
    b.add_text("POINT", "UNITS", "mm");
    b.add_text("POINT", "Y_SCREEN", "+Z");
    return b;
}

MarkerSequence read(const C3dBuilder& b, const MarkerReadOptions& options = {}) {
    return read_c3d_bytes(b.build(), "built.c3d", options);
}

bool mentions(const std::vector<std::string>& lines, const std::string& text) {
    for (const auto& l : lines)
        if (l.find(text) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(C3dSemantics, EveryProcessorAndStorageGivesTheSameSamples) {
    for (Processor p : {Processor::intel, Processor::dec, Processor::mips})
        for (float scale : {-0.5f, 0.5f}) {
            SCOPED_TRACE(std::string(c3d::processor_name(p)) + (scale < 0 ? " float" : " integer"));
            C3dBuilder b = file_with({"A", "B"}, 4, p, scale);
            b.frames[2][1].residual_word = -1;
            const MarkerSequence m = read(b);
            ASSERT_EQ(m.marker_count(), 2);
            ASSERT_EQ(m.frame_count(), 4);
            for (int f = 0; f < 4; ++f)
                for (int k = 0; k < 2; ++k) {
                    if (f == 2 && k == 1) {
                        EXPECT_TRUE(m.at(f, k).array().isNaN().all());
                        EXPECT_TRUE(std::isnan(m.residuals[static_cast<std::size_t>(f * 2 + k)]));
                        continue;
                    }
                    const C3dSample s = sample(f, k);
                    // Z-up millimetres (x, y, z) -> Y-up metres (x, z, -y).
                    EXPECT_FLOAT_EQ(m.at(f, k).x(), s.x / 1000);
                    EXPECT_FLOAT_EQ(m.at(f, k).y(), s.z / 1000);
                    EXPECT_FLOAT_EQ(m.at(f, k).z(), -s.y / 1000);
                    // Residual word 0x0203: cameras 0x02, residual 3 x |scale|.
                    EXPECT_FLOAT_EQ(m.residuals[static_cast<std::size_t>(f * 2 + k)], 1.5f);
                }
        }
}

TEST(C3dSemantics, LabelsBeyondUsedAreIgnoredAndLabels2Continues) {
    C3dBuilder b = file_with({"A", "B", "C", "D"}, 2);
    b.parameters[0].numbers = {2};  // POINT:USED 2 of 4 labels
    b.header_points = 2;
    for (auto& frame : b.frames) frame.resize(2);
    EXPECT_EQ(read(b).names, (std::vector<std::string>{"A", "B"}));

    C3dBuilder c = file_with({"A", "B"}, 2);
    for (auto& frame : c.frames) frame.push_back(sample(0, 2));
    c.header_points = 3;
    c.parameters[0].numbers = {3};
    c.add_strings("POINT", "LABELS2", {"C"});
    EXPECT_EQ(read(c).names, (std::vector<std::string>{"A", "B", "C"}));
}

TEST(C3dSemantics, MissingAndRepeatedLabelsAreNamed) {
    C3dBuilder b = file_with({"LKNE", "LKNE", ""}, 2);
    for (auto& frame : b.frames) frame.push_back(sample(0, 3));
    b.header_points = 4;
    b.parameters[0].numbers = {4};
    std::vector<std::string> warnings;
    MarkerReadOptions options;
    options.warnings = &warnings;
    EXPECT_EQ(read(b, options).names, (std::vector<std::string>{"LKNE", "LKNE_2", "unlabelled_3", "unlabelled_4"}));
    EXPECT_TRUE(mentions(warnings, "renamed")) << ::testing::PrintToString(warnings);
    EXPECT_TRUE(mentions(warnings, "unlabelled_N")) << ::testing::PrintToString(warnings);
}

TEST(C3dSemantics, SubjectPrefixes) {
    C3dBuilder one = file_with({"Sam:LKNE", "Sam:RKNE"}, 2);
    one.add_strings("SUBJECTS", "LABEL_PREFIXES", {"Sam:"});
    EXPECT_EQ(read(one).names, (std::vector<std::string>{"LKNE", "RKNE"}));
    MarkerReadOptions keep;
    keep.strip_prefixes = false;
    EXPECT_EQ(read(one, keep).names, (std::vector<std::string>{"Sam:LKNE", "Sam:RKNE"}));

    // Two subjects in the same marker set: the prefixes are what tells them apart.
    C3dBuilder two = file_with({"Sam:LKNE", "Kim:LKNE"}, 2);
    two.add_strings("SUBJECTS", "LABEL_PREFIXES", {"Sam:", "Kim:"});
    std::vector<std::string> warnings;
    MarkerReadOptions options;
    options.warnings = &warnings;
    EXPECT_EQ(read(two, options).names, (std::vector<std::string>{"Sam:LKNE", "Kim:LKNE"}));
    EXPECT_TRUE(mentions(warnings, "prefixes kept")) << ::testing::PrintToString(warnings);
}

TEST(C3dSemantics, NonMarkerPointsAreSkippedUnlessKept) {
    C3dBuilder b = file_with({"Sam:LKNE", "Sam:LKneeAngles", "Sam:LHipPower", "Sam:Custom", "PELO", "PELA", "PELL",
                              "PELP", "RFTO", "Sam:CentreOfMass"},
                             2);
    b.add_strings("SUBJECTS", "LABEL_PREFIXES", {"Sam:"});
    b.add_strings("POINT", "ANGLES", {"Sam:LKneeAngles"});  // listed with its prefix
    b.add_strings("POINT", "POWERS", {"LHipPower"});        // listed without
    b.add_strings("POINT", "TYPE_GROUPS", {"CUSTOMS", "CUSTOM"});
    b.add_strings("POINT", "CUSTOMS", {"Custom"});
    // A lone STEM+O is a marker; the full PEL quartet is a segment's axes.
    EXPECT_EQ(read(b).names, (std::vector<std::string>{"LKNE", "RFTO"}));
    MarkerReadOptions keep;
    keep.keep_non_markers = true;
    EXPECT_EQ(read(b, keep).marker_count(), 10);
}

TEST(C3dSemantics, DefaultsWhenParametersAreAbsent) {
    C3dBuilder b;
    b.rate = 250;
    b.scale = -1;
    b.frames = {{sample(0, 0)}, {sample(1, 0)}};
    b.add_int("POINT", "USED", 1);
    std::vector<std::string> warnings;
    MarkerReadOptions options;
    options.warnings = &warnings;
    const MarkerSequence m = read(b, options);
    EXPECT_EQ(m.rate, 250);  // the header's rate
    EXPECT_EQ(m.source_units, "mm");
    EXPECT_EQ(m.source_up_axis, "Z");
    EXPECT_EQ(m.names, std::vector<std::string>{"unlabelled_1"});
    EXPECT_FLOAT_EQ(m.at(0, 0).y(), sample(0, 0).z / 1000);
    EXPECT_TRUE(mentions(warnings, "POINT:UNITS")) << ::testing::PrintToString(warnings);
    EXPECT_TRUE(mentions(warnings, "Y_SCREEN")) << ::testing::PrintToString(warnings);

    // No POINT:USED: the header's count.
    C3dBuilder h = file_with({"A", "B"}, 2);
    h.parameters.erase(h.parameters.begin());
    EXPECT_EQ(read(h).marker_count(), 2);
    // A header count of 0: POINT:USED's.
    C3dBuilder u = file_with({"A", "B"}, 2);
    u.header_points = 0;
    EXPECT_EQ(read(u).marker_count(), 2);
}

TEST(C3dSemantics, ZeroSamplesByOption) {
    C3dBuilder b = file_with({"A"}, 3);
    b.frames[1][0] = {0, 0, 0, 5};
    EXPECT_EQ(read(b).at(1, 0), Eigen::Vector3f::Zero());
    MarkerReadOptions zeros;
    zeros.zero_is_missing = true;
    const MarkerSequence m = read(b, zeros);
    EXPECT_TRUE(m.is_missing(1, 0));
    EXPECT_FALSE(m.is_missing(0, 0));
}

TEST(C3dSemantics, FrameNumbersOfShortAndLongTakes) {
    C3dBuilder b = file_with({"A"}, 3);
    b.first_frame = 250;
    EXPECT_EQ(read(b).first_frame, 250);
    // TRIAL fields that disagree with the header (left over from cropping) are ignored.
    C3dBuilder stale = b;
    stale.parameters.push_back({"TRIAL", "ACTUAL_START_FIELD", 2, {2}, {100, 0}, {}});
    stale.parameters.push_back({"TRIAL", "ACTUAL_END_FIELD", 2, {2}, {102, 0}, {}});
    EXPECT_EQ(read(stale).first_frame, 250);
    // TRIAL fields: two 16-bit words, low first (70000 = 4464 + 65536), widening the header's.
    C3dBuilder wide = file_with({"A"}, 3);
    wide.first_frame = 4464;
    wide.parameters.push_back({"TRIAL", "ACTUAL_START_FIELD", 2, {2}, {4464, 1}, {}});
    wide.parameters.push_back({"TRIAL", "ACTUAL_END_FIELD", 2, {2}, {4466, 1}, {}});
    const MarkerSequence m = read(wide);
    EXPECT_EQ(m.first_frame, 70000);
    EXPECT_EQ(m.frame_count(), 3);
    // A saturated header: the TRIAL fields give the range.
    C3dBuilder saturated = wide;
    saturated.first_frame = 65535;
    EXPECT_EQ(read(saturated).first_frame, 70000);
    EXPECT_EQ(read(saturated).frame_count(), 3);
    // Saturated without TRIAL fields: POINT:FRAMES gives the count, and must fit in the file.
    C3dBuilder counted = file_with({"A"}, 3);
    counted.first_frame = 65535;
    counted.add_int("POINT", "FRAMES", 3);
    EXPECT_EQ(read(counted).frame_count(), 3);
    counted.parameters.back().numbers = {30000};
    EXPECT_THROW(read(counted), ParseError);
}

TEST(C3dSemantics, UnitsAndAxes) {
    C3dBuilder b = file_with({"A"}, 1);
    b.parameters[4].strings = {"m"};
    b.parameters[4].dims = {1};
    b.parameters[5].strings = {"+Y"};
    const MarkerSequence m = read(b);
    EXPECT_EQ(m.source_units, "m");
    EXPECT_EQ(m.source_up_axis, "Y");
    EXPECT_FLOAT_EQ(m.at(0, 0).x(), sample(0, 0).x);
    EXPECT_FLOAT_EQ(m.at(0, 0).y(), sample(0, 0).y);
    EXPECT_FLOAT_EQ(m.at(0, 0).z(), sample(0, 0).z);
    b.parameters[4].strings = {"ft"};
    b.parameters[4].dims = {2};
    EXPECT_THROW(read(b), ParseError);
}
