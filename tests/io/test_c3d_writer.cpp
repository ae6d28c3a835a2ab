// write_c3d: the file follows the C3D layout byte for byte, and read_c3d reads back what was
// written (names, rate, first frame, positions to float precision, missing samples as NaN).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/c3d.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

MarkerSequence synthetic(int markers, int frames) {
    MarkerSequence m;
    for (int k = 0; k < markers; ++k) m.names.push_back("M" + std::to_string(k));
    m.rate = 60;
    m.first_frame = 1000;
    m.resize(frames);
    for (int f = 0; f < frames; ++f)
        for (int k = 0; k < markers; ++k)
            m.at(f, k) = Eigen::Vector3f(0.01f * k - 1.5f, 0.9f + 0.001f * f, 0.3f - 0.002f * k + 0.0001f * f);
    return m;
}

// Positions agree to the float rounding of one mm <-> m conversion.
void expect_same_positions(const MarkerSequence& a, const MarkerSequence& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (std::size_t i = 0; i < a.positions.size(); ++i) {
        ASSERT_EQ(a.positions[i].allFinite(), b.positions[i].allFinite()) << "sample " << i;
        if (!a.positions[i].allFinite()) {
            ASSERT_TRUE(b.positions[i].array().isNaN().all()) << "sample " << i;
            continue;
        }
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(a.positions[i][c], b.positions[i][c], 1.2e-7f * std::max(1.0f, std::fabs(a.positions[i][c])))
                << "sample " << i;
    }
}

std::uint16_t le16(const std::string& s, std::size_t at) {
    return static_cast<std::uint16_t>(static_cast<unsigned char>(s[at]) | (static_cast<unsigned char>(s[at + 1]) << 8));
}
float le_float(const std::string& s, std::size_t at) {
    std::uint32_t bits = 0;
    for (int i = 3; i >= 0; --i) bits = (bits << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

// Byte offset of a parameter's data in a written file.
std::size_t data_offset(const std::string& bytes, const char* group, const char* name) {
    const c3d::Bytes view(bytes, "written.c3d");
    const c3d::ParameterSection section = c3d::parse_parameters(view, 512, bytes.size());
    const c3d::Parameter* p = section.find(group, name);
    if (!p) throw Error(std::string("no parameter ") + group + ":" + name);
    return p->offset + 2 + p->name.size() + 2 + 2 + p->dims.size();
}

}  // namespace

TEST(C3dWriter, RealFilesRoundTrip) {
    HUECAP_REQUIRE_DATA(dir, "c3d");
    const fs::path out = huecap::test::scratch_dir("c3d_writer_real") / "round_trip.c3d";
    for (const char* name : {"c3d.org_sample01/Eb015pr.c3d", "c3d.org_sample01/Eb015vi.c3d", "PiG_Motion-FlatFoot-Full.c3d",
                             "cmu_85_02.c3d", "optitrack_mocap36.c3d", "qualisys_55markers.c3d"}) {
        SCOPED_TRACE(name);
        const MarkerSequence original = read_c3d(dir / name);
        write_c3d(original, out);
        const MarkerSequence back = read_c3d(out);
        EXPECT_EQ(back.names, original.names);
        EXPECT_EQ(back.rate, original.rate);
        EXPECT_EQ(back.first_frame, original.first_frame);
        EXPECT_EQ(back.frame_count(), original.frame_count());
        EXPECT_EQ(back.source_units, "mm");
        EXPECT_EQ(back.source_up_axis, "Z");
        expect_same_positions(original, back);
        // Residuals in 0.1 mm steps up to 25.5 mm.
        ASSERT_EQ(back.residuals.size(), original.residuals.size());
        for (std::size_t i = 0; i < back.residuals.size(); ++i) {
            if (std::isnan(original.residuals[i])) {
                ASSERT_TRUE(std::isnan(back.residuals[i]));
                continue;
            }
            ASSERT_NEAR(back.residuals[i], std::min(original.residuals[i], 25.5f), 0.05f + 1e-5f) << i;
        }
    }
    // Nothing but the output is left in the folder.
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(out.parent_path())) ++files;
    EXPECT_EQ(files, 1);
}

TEST(C3dWriter, WrittenFileFollowsTheLayout) {
    MarkerSequence m = synthetic(3, 5);
    m.at(2, 1) = missing_position();
    const fs::path out = huecap::test::scratch_dir("c3d_writer_layout") / "layout.c3d";
    write_c3d(m, out);
    const std::string bytes = read_file(out);
    ASSERT_EQ(bytes.size() % 512, 0u);
    EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 2);     // parameters at block 2
    EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0x50);  // key
    EXPECT_EQ(le16(bytes, 2), 3);                           // points
    EXPECT_EQ(le16(bytes, 6), 1000);                        // first frame
    EXPECT_EQ(le16(bytes, 8), 1004);                        // last frame
    EXPECT_LT(le_float(bytes, 12), 0.0f);                   // float storage
    EXPECT_EQ(le_float(bytes, 20), 60.0f);                  // rate
    EXPECT_EQ(static_cast<unsigned char>(bytes[512 + 1]), 0x50);
    EXPECT_EQ(static_cast<unsigned char>(bytes[512 + 3]), 84);  // Intel
    const std::size_t data_block = le16(bytes, 16);
    EXPECT_EQ(le16(bytes, data_offset(bytes, "POINT", "DATA_START")), data_block);
    EXPECT_EQ(le16(bytes, data_offset(bytes, "POINT", "USED")), 3);
    EXPECT_EQ(le16(bytes, data_offset(bytes, "POINT", "FRAMES")), 5);
    EXPECT_EQ(bytes.substr(data_offset(bytes, "POINT", "UNITS"), 2), "mm");
    EXPECT_EQ(bytes.substr(data_offset(bytes, "POINT", "Y_SCREEN"), 2), "+Z");
    const std::size_t data = (data_block - 1) * 512;
    EXPECT_EQ(bytes.size(), data + (5 * 3 * 16 + 511) / 512 * 512);
    // Frame 0, marker 1: Y-up metres (x, y, z) stored as Z-up mm (x, -z, y).
    const Eigen::Vector3f p = m.at(0, 1);
    EXPECT_FLOAT_EQ(le_float(bytes, data + 16), p.x() * 1000);
    EXPECT_FLOAT_EQ(le_float(bytes, data + 20), -p.z() * 1000);
    EXPECT_FLOAT_EQ(le_float(bytes, data + 24), p.y() * 1000);
    EXPECT_GE(le_float(bytes, data + 28), 0.0f);
    // Frame 2, marker 1 is missing: residual -1.
    EXPECT_EQ(le_float(bytes, data + (2 * 3 + 1) * 16 + 12), -1.0f);
}

TEST(C3dWriter, ManyMarkersGapsAndZeros) {
    MarkerSequence m = synthetic(300, 20);  // more than 255 labels: LABELS and LABELS2
    for (int f = 3; f < 9; ++f) m.at(f, 299) = missing_position();
    m.at(5, 0) = Eigen::Vector3f::Zero();
    m.names[7] = "";
    const fs::path out = huecap::test::scratch_dir("c3d_writer_many") / "many.c3d";
    write_c3d(m, out);
    const MarkerSequence back = read_c3d(out);
    ASSERT_EQ(back.marker_count(), 300);
    EXPECT_EQ(back.names[299], "M299");
    EXPECT_EQ(back.names[7], "unlabelled_8");
    EXPECT_EQ(back.first_frame, 1000);
    EXPECT_EQ(back.missing_count(299), 6);
    EXPECT_EQ(back.at(5, 0), Eigen::Vector3f::Zero());
    expect_same_positions(m, back);

    MarkerReadOptions zeros;
    zeros.zero_is_missing = true;
    const MarkerSequence without_zeros = read_c3d(out, zeros);
    EXPECT_TRUE(without_zeros.is_missing(5, 0));
    EXPECT_EQ(without_zeros.missing_count(0), 1);
}

TEST(C3dWriter, LongTakesKeepTheirFrameCount) {
    MarkerSequence m = synthetic(1, 70000);  // past the header's 16-bit frame numbers
    m.first_frame = 5;
    const fs::path out = huecap::test::scratch_dir("c3d_writer_long") / "long.c3d";
    write_c3d(m, out);
    const MarkerSequence back = read_c3d(out);
    EXPECT_EQ(back.frame_count(), 70000);
    EXPECT_EQ(back.first_frame, 5);
    expect_same_positions(m, back);
}

TEST(C3dWriter, RefusesWhatC3dCannotHoldAndLeavesNoFile) {
    const fs::path dir = huecap::test::scratch_dir("c3d_writer_refuse");
    MarkerSequence m = synthetic(2, 3);
    m.rate = 0;
    EXPECT_THROW(write_c3d(m, dir / "bad.c3d"), Error);
    m = synthetic(2, 3);
    m.names[1] = std::string(300, 'x');
    EXPECT_THROW(write_c3d(m, dir / "bad.c3d"), Error);
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(C3dReader, UpAxisAndUnitsFollowTheParameters) {
    const MarkerSequence m = synthetic(4, 6);
    const fs::path dir = huecap::test::scratch_dir("c3d_axes_units");
    write_c3d(m, dir / "z.c3d");
    const std::string z_up = read_file(dir / "z.c3d");

    // The same numbers declared Y-up are taken as they are: file (x, y, z) -> (x, y, z).
    std::string y_up = z_up;
    y_up[data_offset(y_up, "POINT", "Y_SCREEN") + 1] = 'Y';
    const MarkerSequence as_y = read_c3d_bytes(y_up, "y_up.c3d");
    EXPECT_EQ(as_y.source_up_axis, "Y");
    for (int f = 0; f < 6; ++f)
        for (int k = 0; k < 4; ++k) {
            // Z-up read gave (x, z, -y) of the file numbers.
            const Eigen::Vector3f zr = m.at(f, k), yr = as_y.at(f, k);
            EXPECT_NEAR(yr.x(), zr.x(), 1e-6f);
            EXPECT_NEAR(yr.y(), -zr.z(), 1e-6f);
            EXPECT_NEAR(yr.z(), zr.y(), 1e-6f);
        }
    // Declared X-up: still a rotation taking the declared up axis to +Y.
    std::string x_up = z_up;
    x_up[data_offset(x_up, "POINT", "Y_SCREEN") + 1] = 'X';
    const MarkerSequence as_x = read_c3d_bytes(x_up, "x_up.c3d");
    EXPECT_EQ(as_x.source_up_axis, "X");
    EXPECT_NEAR(as_x.at(0, 0).y(), m.at(0, 0).x(), 1e-6f);

    const std::size_t units = data_offset(z_up, "POINT", "UNITS");
    std::string cm = z_up;
    cm.replace(units, 2, "cm");
    const MarkerSequence as_cm = read_c3d_bytes(cm, "cm.c3d");
    EXPECT_EQ(as_cm.source_units, "cm");
    EXPECT_NEAR(as_cm.at(1, 1).y(), 10 * m.at(1, 1).y(), 1e-5f);
    std::string metres = z_up;
    metres.replace(units, 2, std::string("m\0", 2));
    EXPECT_NEAR(read_c3d_bytes(metres, "m.c3d").at(1, 1).y(), 1000 * m.at(1, 1).y(), 1e-2f);
    std::string unknown = z_up;
    unknown.replace(units, 2, "qq");
    try {
        (void)read_c3d_bytes(unknown, "unknown_units.c3d");
        FAIL() << "expected ParseError";
    } catch (const ParseError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("unknown_units.c3d"), std::string::npos) << what;
        EXPECT_NE(what.find("POINT:UNITS"), std::string::npos) << what;
        EXPECT_NE(what.find("qq"), std::string::npos) << what;
        EXPECT_NE(what.find("byte "), std::string::npos) << what;
    }
}
