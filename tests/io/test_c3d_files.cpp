// Every C3D recording in the shared data loads with the figures that SOURCES.md gives for it.
#include <gtest/gtest.h>

#include <cmath>

#include "huecap/io/c3d.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

// From ../shared/data/SOURCES.md.
struct Expected {
    const char* file;
    int markers;
    int frames;
    double rate;
    int first_frame;
    double invalid_fraction;  // of all marker samples
};
constexpr Expected kFiles[] = {
    {"c3d/c3d.org_sample01/Eb015pi.c3d", 26, 450, 50, 1, 0.019},
    {"c3d/c3d.org_sample01/Eb015pr.c3d", 26, 450, 50, 1, 0.019},
    {"c3d/c3d.org_sample01/Eb015si.c3d", 26, 450, 50, 1, 0.019},
    {"c3d/c3d.org_sample01/Eb015sr.c3d", 26, 450, 50, 1, 0.019},
    {"c3d/c3d.org_sample01/Eb015vi.c3d", 26, 450, 50, 1, 0.019},
    {"c3d/c3d.org_sample01/Eb015vr.c3d", 26, 450, 50, 1, 0.019},
    // 35 markers: one LFHD gap of 30 frames.
    {"c3d/PiG_Motion-FlatFoot-Full.c3d", 35, 315, 100, 148, 30.0 / (35 * 315)},
    {"c3d/cmu_85_02.c3d", 41, 810, 120, 1, 0.0},
    {"c3d/optitrack_mocap36.c3d", 36, 1380, 100, 1, 0.166},
    {"c3d/qualisys_55markers.c3d", 55, 340, 200, 705, 0.0},
};

double invalid_fraction(const MarkerSequence& m) {
    std::size_t missing = 0;
    for (const auto& p : m.positions) missing += p.allFinite() ? 0 : 1;
    return static_cast<double>(missing) / static_cast<double>(m.positions.size());
}

int highest_marker_by_axis(const MarkerSequence& m, int frame, int axis) {
    int best = -1;
    for (int k = 0; k < m.marker_count(); ++k)
        if (!m.is_missing(frame, k) && (best < 0 || m.at(frame, k)[axis] > m.at(frame, best)[axis])) best = k;
    return best;
}

}  // namespace

class C3dFile : public ::testing::TestWithParam<Expected> {};

TEST_P(C3dFile, LoadsWithTheDocumentedFigures) {
    const Expected& e = GetParam();
    HUECAP_REQUIRE_DATA(path, e.file);
    const MarkerSequence m = read_c3d(path);
    EXPECT_EQ(m.marker_count(), e.markers);
    EXPECT_EQ(m.frame_count(), e.frames);
    EXPECT_DOUBLE_EQ(m.rate, e.rate);
    EXPECT_EQ(m.first_frame, e.first_frame);
    EXPECT_NEAR(invalid_fraction(m), e.invalid_fraction, 0.002);
    EXPECT_EQ(m.source_format, "c3d");
    EXPECT_EQ(m.source_units, "mm");
    EXPECT_EQ(m.source_up_axis, "Z");
    ASSERT_EQ(m.positions.size(), static_cast<std::size_t>(e.markers) * e.frames);
    ASSERT_EQ(m.residuals.size(), m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        // Residuals exactly where samples exist; none negative.
        ASSERT_EQ(std::isnan(m.residuals[i]), !m.positions[i].allFinite()) << i;
        if (!std::isnan(m.residuals[i])) {
            ASSERT_GE(m.residuals[i], 0.0f);
        }
    }
    // Metres, Y-up: everyone stands on a floor near y = 0, nobody is taller than 2.5 m, and the
    // highest point of the body is well above the lowest (Z-up files were turned upright).
    float lowest = 1e9f, highest = -1e9f;
    for (const auto& p : m.positions)
        if (p.allFinite()) {
            lowest = std::min(lowest, p.y());
            highest = std::max(highest, p.y());
        }
    EXPECT_GT(lowest, -0.2f);
    EXPECT_LT(highest, 2.5f);
    EXPECT_GT(highest - lowest, 0.5f);
}

INSTANTIATE_TEST_SUITE_P(SharedData, C3dFile, ::testing::ValuesIn(kFiles));

TEST(C3dFiles, SixEncodingsOfOneWalkDecodeAlike) {
    HUECAP_REQUIRE_DATA(dir, "c3d/c3d.org_sample01");
    const MarkerSequence reference = read_c3d(dir / "Eb015pr.c3d");
    for (const char* name : {"Eb015pi", "Eb015si", "Eb015sr", "Eb015vi", "Eb015vr"}) {
        SCOPED_TRACE(name);
        const MarkerSequence m = read_c3d(dir / (std::string(name) + ".c3d"));
        ASSERT_EQ(m.names, reference.names);
        ASSERT_EQ(m.positions.size(), reference.positions.size());
        const bool integer = std::string(name).back() == 'i';
        // Integer files store multiples of POINT:SCALE = 1/12 mm.
        const float tolerance = integer ? 0.5f * (1.0f / 12.0f) * 1e-3f : 1e-7f;
        int missing = 0;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            ASSERT_EQ(m.positions[i].allFinite(), reference.positions[i].allFinite()) << "sample " << i;
            if (!m.positions[i].allFinite()) {
                ++missing;
                continue;
            }
            ASSERT_LE((m.positions[i] - reference.positions[i]).cwiseAbs().maxCoeff(), tolerance) << "sample " << i;
            ASSERT_NEAR(m.residuals[i], reference.residuals[i], 1e-4f) << "sample " << i;
        }
        EXPECT_GT(missing, 0);
    }
    // Labels beyond POINT:USED are not markers.
    EXPECT_EQ(reference.names.front(), "RFT1");
    EXPECT_EQ(reference.find("TR2"), -1);
}

TEST(C3dFiles, PlugInGaitKeepsRealMarkersByDefault) {
    HUECAP_REQUIRE_DATA(path, "c3d/PiG_Motion-FlatFoot-Full.c3d");
    const MarkerSequence m = read_c3d(path);
    ASSERT_EQ(m.marker_count(), 35);
    for (const char* model_output : {"LHipAngles", "LGroundReactionForce", "LAnkleMoment", "LAnklePower", "PELO",
                                     "HEDA", "TRXP", "CentreOfMass", "CentreOfMassFloor"})
        EXPECT_EQ(m.find(model_output), -1) << model_output;
    for (const char* marker : {"LFHD", "RFHD", "C7", "LASI", "RTOE", "LHEE"}) EXPECT_GE(m.find(marker), 0) << marker;

    // LFHD: one gap of 30 consecutive frames; every other marker complete.
    const int lfhd = m.find("LFHD");
    int first_missing = -1, last_missing = -1, missing = 0;
    for (int f = 0; f < m.frame_count(); ++f)
        if (m.is_missing(f, lfhd)) {
            if (first_missing < 0) first_missing = f;
            last_missing = f;
            ++missing;
        }
    EXPECT_EQ(missing, 30);
    EXPECT_EQ(last_missing - first_missing + 1, 30);
    for (int k = 0; k < m.marker_count(); ++k)
        if (k != lfhd) {
            EXPECT_EQ(m.missing_count(k), 0) << m.names[k];
        }

    MarkerReadOptions keep;
    keep.keep_non_markers = true;
    const MarkerSequence all = read_c3d(path, keep);
    EXPECT_EQ(all.marker_count(), 193);
    EXPECT_GE(all.find("LHipAngles"), 0);
    EXPECT_GE(all.find("PELO"), 0);
    // The real markers are the same samples either way.
    const int in_all = all.find("LFHD");
    for (int f = 0; f < m.frame_count(); ++f)
        if (!m.is_missing(f, lfhd)) {
            EXPECT_EQ(m.at(f, lfhd), all.at(f, in_all));
        }
}

TEST(C3dFiles, PlugInGaitCalibrationHasTheSameMarkerSet) {
    HUECAP_REQUIRE_DATA(calibration_path, "c3d/PiG_Calibration-FlatFoot-Full.c3d");
    const MarkerSequence calibration = read_c3d(calibration_path);
    EXPECT_EQ(calibration.frame_count(), 94);
    const MarkerSequence motion = read_c3d(*huecap_data_dir_ / "c3d/PiG_Motion-FlatFoot-Full.c3d");
    auto sorted = [](std::vector<std::string> v) {
        std::sort(v.begin(), v.end());
        return v;
    };
    EXPECT_EQ(sorted(calibration.names), sorted(motion.names));
}

TEST(C3dFiles, CmuLabelPrefixIsStrippedByOption) {
    HUECAP_REQUIRE_DATA(path, "c3d/cmu_85_02.c3d");
    const MarkerSequence stripped = read_c3d(path);
    MarkerReadOptions keep;
    keep.strip_prefixes = false;
    const MarkerSequence prefixed = read_c3d(path, keep);
    ASSERT_EQ(stripped.marker_count(), 41);
    ASSERT_EQ(prefixed.marker_count(), 41);
    for (int k = 0; k < 41; ++k) {
        EXPECT_EQ(prefixed.names[k], "Male:" + stripped.names[k]);
        EXPECT_EQ(stripped.names[k].find(':'), std::string::npos);
    }
    EXPECT_GE(stripped.find("LFHD"), 0);
    EXPECT_GE(prefixed.find("Male:LFHD"), 0);
    EXPECT_EQ(stripped.positions, prefixed.positions);

    // Z-up converted to Y-up: standing at the start of the take (85_02 later turns acrobatic),
    // the head is highest and the toes lowest.
    const int head = stripped.find("LFHD"), toe = stripped.find("LTOE");
    EXPECT_GT(stripped.at(0, head).y(), 1.3f);
    EXPECT_LT(stripped.at(0, toe).y(), 0.3f);
    const std::string top = stripped.names[highest_marker_by_axis(stripped, 0, 1)];
    EXPECT_NE(top.find("HD"), std::string::npos) << top;
}

TEST(C3dFiles, QualisysStartsAtFrame705AndCarriesResiduals) {
    HUECAP_REQUIRE_DATA(path, "c3d/qualisys_55markers.c3d");
    const MarkerSequence m = read_c3d(path);
    EXPECT_EQ(m.first_frame, 705);
    EXPECT_GE(m.find("L_IAS"), 0);
    EXPECT_GE(m.find("CV7"), 0);
    // QTM writes Y_SCREEN "-Z" for data whose floor is z = 0: the head still ends up on top.
    const int head = m.find("L_HDF"), foot = m.find("L_FM1");
    ASSERT_GE(head, 0);
    ASSERT_GE(foot, 0);
    EXPECT_GT(m.at(0, head).y(), m.at(0, foot).y() + 1.0f);
    int positive = 0;
    for (float r : m.residuals) positive += r > 0 ? 1 : 0;
    EXPECT_GT(positive, static_cast<int>(m.residuals.size()) / 2);
}

TEST(C3dFiles, OptiTrackSurvivesItsMalformedLabelDescription) {
    HUECAP_REQUIRE_DATA(path, "c3d/optitrack_mocap36.c3d");
    const MarkerSequence m = read_c3d(path);
    ASSERT_EQ(m.marker_count(), 36);
    for (const std::string& name : m.names) EXPECT_EQ(name.rfind("Skeleton_", 0), 0u) << name;
    EXPECT_EQ(m.names.front(), "Skeleton_Hip2");
    EXPECT_EQ(m.names.back(), "Skeleton_RFoot2");

    // The repair is reported, with where it happened.
    std::vector<std::string> warnings;
    MarkerReadOptions options;
    options.warnings = &warnings;
    (void)read_c3d(path, options);
    bool reported = false;
    for (const std::string& w : warnings)
        reported |= w.find("LABELS") != std::string::npos && w.find("byte ") != std::string::npos &&
                    w.find("description") != std::string::npos;
    EXPECT_TRUE(reported) << ::testing::PrintToString(warnings);
}

TEST(C3dFiles, WarningsSayWhatWasLeftOut) {
    HUECAP_REQUIRE_DATA(path, "c3d/PiG_Motion-FlatFoot-Full.c3d");
    std::vector<std::string> warnings;
    MarkerReadOptions options;
    options.warnings = &warnings;
    (void)read_c3d(path, options);
    bool reported = false;
    for (const std::string& w : warnings) reported |= w.find("left out 158 non-marker points") != std::string::npos;
    EXPECT_TRUE(reported) << ::testing::PrintToString(warnings);
}
