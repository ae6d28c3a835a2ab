// Broken C3D files: truncated, wrong key or pointers, absurd counts, random byte flips. Each
// gives a ParseError naming the file and the byte, never a crash or a read out of bounds
// (these tests also run under AddressSanitizer and UndefinedBehaviorSanitizer). Every damaged
// copy lives in a buffer of exactly its size, so a read past its end is caught.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/c3d.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

const char* const kRealFiles[] = {
    "c3d/c3d.org_sample01/Eb015pi.c3d", "c3d/c3d.org_sample01/Eb015sr.c3d", "c3d/c3d.org_sample01/Eb015vr.c3d",
    "c3d/c3d.org_sample01/Eb015vi.c3d", "c3d/PiG_Motion-FlatFoot-Full.c3d", "c3d/PiG_Calibration-FlatFoot-Full.c3d",
    "c3d/cmu_85_02.c3d",                "c3d/optitrack_mocap36.c3d",        "c3d/qualisys_55markers.c3d",
};

enum class Outcome { parsed, parse_error };

// Reads a copy of `bytes` held in an exact-size heap block.
Outcome read_exact(std::string_view bytes, const std::string& name, MarkerSequence* out = nullptr,
                   std::string* message = nullptr, const MarkerReadOptions& options = {}) {
    const std::unique_ptr<char[]> block(new char[bytes.size() + (bytes.empty() ? 1 : 0)]);
    std::copy(bytes.begin(), bytes.end(), block.get());
    try {
        MarkerSequence m = read_c3d_bytes(std::string_view(block.get(), bytes.size()), name, options);
        // Whatever parses is self-consistent.
        EXPECT_EQ(m.positions.size(), static_cast<std::size_t>(m.frame_count()) * m.names.size());
        EXPECT_EQ(m.residuals.size(), m.positions.size());
        if (out) *out = std::move(m);
        return Outcome::parsed;
    } catch (const ParseError& e) {
        if (message) *message = e.what();
        return Outcome::parse_error;
    }
}

void expect_parse_error(std::string_view bytes, const std::string& name, const std::string& mention) {
    std::string message;
    ASSERT_EQ(read_exact(bytes, name, nullptr, &message), Outcome::parse_error) << name;
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find("byte "), std::string::npos) << message;
    EXPECT_NE(message.find(mention), std::string::npos) << message;
}

void put16(std::string& bytes, std::size_t at, int value) {
    bytes[at] = static_cast<char>(value & 0xff);
    bytes[at + 1] = static_cast<char>((value >> 8) & 0xff);
}

// Byte offset of a parameter's data (Intel files).
std::size_t data_offset(const std::string& bytes, const char* group, const char* name) {
    const c3d::Bytes view(bytes, "probe.c3d");
    const std::size_t start = (static_cast<unsigned char>(bytes[0]) - 1) * c3d::kBlockSize;
    const c3d::ParameterSection section = c3d::parse_parameters(view, start, bytes.size());
    const c3d::Parameter* p = section.find(group, name);
    if (!p) throw Error(std::string("no parameter ") + group + ":" + name);
    return p->offset + 2 + p->name.size() + 2 + 2 + p->dims.size();
}

// Where the data section of an intact file starts (its header words are in its processor's order).
std::size_t data_start_of(const std::string& bytes) {
    return (c3d::read_header(c3d::Bytes(bytes, "intact.c3d")).data_block - 1) * c3d::kBlockSize;
}

std::string small_written_file() {
    MarkerSequence m;
    m.names = {"LASI", "RASI", "LKNE"};
    m.rate = 100;
    m.resize(8);
    for (int f = 0; f < 8; ++f)
        for (int k = 0; k < 3; ++k) m.at(f, k) = Eigen::Vector3f(0.1f * k, 1.0f, 0.01f * f);
    m.at(4, 2) = missing_position();
    const fs::path path = huecap::test::scratch_dir("c3d_malformed_small") / "small.c3d";
    write_c3d(m, path);
    return read_file(path);
}

}  // namespace

TEST(C3dMalformed, TruncatedFilesFailCleanly) {
    HUECAP_REQUIRE_DATA(dir, "c3d");
    for (const char* rel : kRealFiles) {
        SCOPED_TRACE(rel);
        const std::string bytes = read_file(*huecap_data_dir_ / rel);
        MarkerSequence full;
        ASSERT_EQ(read_exact(bytes, rel, &full), Outcome::parsed);
        const std::size_t data_start = data_start_of(bytes);
        // Every byte of the header and the parameter section's start, a walk over the
        // parameters and into the data, then a few cuts through the data.
        std::vector<std::size_t> cuts;
        for (std::size_t at = 0; at < 560; ++at) cuts.push_back(at);
        for (std::size_t at = 560; at < data_start + 1024 && at < bytes.size(); at += 29) cuts.push_back(at);
        for (int i = 1; i < 6; ++i) cuts.push_back(bytes.size() * static_cast<std::size_t>(i) / 6);
        cuts.push_back(bytes.size() - 1);
        for (std::size_t at : cuts) {
            MarkerSequence m;
            std::string message;
            const std::string name = std::string(rel) + "@" + std::to_string(at);
            if (read_exact(std::string_view(bytes).substr(0, at), name, &m, &message) == Outcome::parse_error) {
                ASSERT_NE(message.find(name), std::string::npos) << message;
                ASSERT_NE(message.find("byte "), std::string::npos) << message;
            } else {
                // Only the padding after the last frame may go.
                ASSERT_EQ(m.names, full.names) << name;
                ASSERT_EQ(m.frame_count(), full.frame_count()) << name;
                ASSERT_GT(at, bytes.size() - 512) << name;
            }
        }
        expect_parse_error(std::string_view(bytes).substr(0, bytes.size() / 2), rel, "frame");
    }
}

TEST(C3dMalformed, WrongKeyAndPointers) {
    const std::string good = small_written_file();
    ASSERT_EQ(read_exact(good, "good.c3d"), Outcome::parsed);

    std::string bad = good;
    bad[1] = 0x51;
    expect_parse_error(bad, "key.c3d", "0x50");
    for (int block : {0, 1, 200}) {
        bad = good;
        bad[0] = static_cast<char>(block);
        expect_parse_error(bad, "param_block_" + std::to_string(block) + ".c3d", "byte 0");
    }
    bad = good;
    bad[512 + 3] = 83;
    expect_parse_error(bad, "processor.c3d", "processor type");
    for (int block : {1, 2, 300, 65535}) {
        bad = good;
        put16(bad, 16, block);
        std::string message;
        EXPECT_EQ(read_exact(bad, "data_block.c3d", nullptr, &message), Outcome::parse_error) << block;
        EXPECT_NE(message.find("byte "), std::string::npos) << message;
    }
    // A record pointer that goes backwards, or past the section.
    const std::size_t used = data_offset(good, "POINT", "USED");
    bad = good;
    put16(bad, used - 4, -6);
    expect_parse_error(bad, "backwards.c3d", "pointer");
    bad = good;
    put16(bad, used - 4, 30000);
    expect_parse_error(bad, "past_end.c3d", "pointer");
    // A parameter type that does not exist.
    bad = good;
    bad[used - 2] = 3;
    expect_parse_error(bad, "type.c3d", "parameter type");
}

TEST(C3dMalformed, AbsurdCountsAreRefused) {
    const std::string good = small_written_file();
    std::string bad = good;
    put16(bad, 2, 65535);
    put16(bad, data_offset(bad, "POINT", "USED"), 65535);
    expect_parse_error(bad, "points.c3d", "file ends inside frame");

    bad = good;
    put16(bad, 2, 7);  // header and POINT:USED disagree
    expect_parse_error(bad, "disagree.c3d", "POINT:USED");

    // A saturated header (65535 frames), then 2^31 frames in the TRIAL fields that take over.
    bad = good;
    put16(bad, 8, 65535);
    const std::size_t end_field = data_offset(bad, "TRIAL", "ACTUAL_END_FIELD");
    put16(bad, end_field, 0xffff);
    put16(bad, end_field + 2, 0x7fff);
    expect_parse_error(bad, "frames.c3d", "file ends inside frame");

    // LABELS claiming 255 x 255 characters.
    bad = good;
    const std::size_t labels = data_offset(bad, "POINT", "LABELS");
    bad[labels - 2] = static_cast<char>(255);
    bad[labels - 1] = static_cast<char>(255);
    expect_parse_error(bad, "labels.c3d", "LABELS");

    // No usable rate or scale anywhere.
    bad = good;
    bad.replace(data_offset(bad, "POINT", "RATE"), 4, std::string(4, '\0'));
    bad.replace(20, 4, std::string(4, '\0'));
    expect_parse_error(bad, "rate.c3d", "frame rate");
    bad = good;
    bad.replace(data_offset(bad, "POINT", "SCALE"), 4, std::string(4, '\0'));
    expect_parse_error(bad, "scale.c3d", "scale");
}

TEST(C3dMalformed, RandomByteFlipsNeverCrash) {
    HUECAP_REQUIRE_DATA(dir, "c3d");
    std::mt19937 rng(0xC3D);
    int parsed = 0, refused = 0;
    auto fuzz = [&](const std::string& bytes, const std::string& name, int rounds) {
        const std::size_t data_start = data_start_of(bytes);
        const std::size_t structure = std::min(bytes.size(), data_start + 512);
        for (int round = 0; round < rounds; ++round) {
            std::string damaged = bytes;
            const int flips = 1 + static_cast<int>(rng() % 6);
            for (int i = 0; i < flips; ++i) {
                // Mostly in the header and parameters, where the structure is.
                const std::size_t at = rng() % 10 < 8 ? rng() % structure : rng() % bytes.size();
                damaged[at] = static_cast<char>(rng() & 0xff);
            }
            MarkerReadOptions options;
            options.keep_non_markers = rng() % 2 == 0;
            options.zero_is_missing = rng() % 2 == 0;
            std::string message;
            const std::string label = name + "#" + std::to_string(round);
            if (read_exact(damaged, label, nullptr, &message, options) == Outcome::parsed) {
                ++parsed;
            } else {
                ++refused;
                ASSERT_NE(message.find(label), std::string::npos) << message;
            }
        }
    };
    for (const char* rel : kRealFiles) fuzz(read_file(*huecap_data_dir_ / rel), rel, 8);
    fuzz(small_written_file(), "small.c3d", 400);
    // Both outcomes happen: the flips are not all harmless, nor all fatal.
    EXPECT_GT(parsed, 0);
    EXPECT_GT(refused, 0);
}
