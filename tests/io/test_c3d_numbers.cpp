// C3D number formats: Intel and DEC little-endian integers, MIPS big-endian; IEEE floats in
// both byte orders and DEC's VAX F-floating. Expected bytes are worked out by hand from the
// format definitions, not produced by the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "huecap/error.hpp"
#include "huecap/io/c3d.hpp"

using namespace huecap;
using c3d::Processor;

namespace {
float decode(std::initializer_list<unsigned char> bytes, Processor p) {
    std::vector<unsigned char> b(bytes);
    return c3d::decode_f32(b.data(), p);
}
}  // namespace

TEST(C3dNumbers, IntegersByProcessor) {
    const unsigned char b[2] = {0x34, 0x92};
    EXPECT_EQ(c3d::decode_i16(b, Processor::intel), static_cast<std::int16_t>(0x9234));
    EXPECT_EQ(c3d::decode_i16(b, Processor::dec), static_cast<std::int16_t>(0x9234));
    EXPECT_EQ(c3d::decode_i16(b, Processor::mips), static_cast<std::int16_t>(0x3492));
    EXPECT_EQ(c3d::decode_u16(b, Processor::intel), 0x9234);
    EXPECT_EQ(c3d::decode_i16(b, Processor::intel), -28108);
}

TEST(C3dNumbers, IeeeFloatsInBothByteOrders) {
    EXPECT_EQ(decode({0x00, 0x00, 0x80, 0x3f}, Processor::intel), 1.0f);
    EXPECT_EQ(decode({0x3f, 0x80, 0x00, 0x00}, Processor::mips), 1.0f);
    EXPECT_EQ(decode({0x00, 0x00, 0x20, 0xc1}, Processor::intel), -10.0f);
    EXPECT_EQ(decode({0xc1, 0x20, 0x00, 0x00}, Processor::mips), -10.0f);
}

TEST(C3dNumbers, DecFloatFromTheVaxLayout) {
    // VAX F: 0.1f x 2^(e-128); words little-endian, sign/exponent word first.
    // 1.0 = 0.5 x 2^1: e = 129, fraction bits 0 -> 0x40800000 -> words 0x4080, 0x0000.
    EXPECT_EQ(decode({0x80, 0x40, 0x00, 0x00}, Processor::dec), 1.0f);
    // -2.5 = -(0.625 x 2^2): e = 130, fraction .125 -> 0xC1200000 -> words 0xC120, 0x0000.
    EXPECT_EQ(decode({0x20, 0xc1, 0x00, 0x00}, Processor::dec), -2.5f);
    // 0.1 = 0.8 x 2^-3: e = 125, fraction 0.3 -> 0x3ECCCCCD (rounded): words 0x3ECC, 0xCCCD.
    EXPECT_FLOAT_EQ(decode({0xcc, 0x3e, 0xcd, 0xcc}, Processor::dec), 0.1f);
    // Exponent 0: zero, whatever the fraction; with the sign bit, the reserved operand (no value).
    EXPECT_EQ(decode({0x00, 0x00, 0x34, 0x12}, Processor::dec), 0.0f);
    EXPECT_TRUE(std::isnan(decode({0x00, 0x80, 0x00, 0x00}, Processor::dec)));
    // The largest F-float (e = 255) is beyond IEEE's finite exponent for the same bits.
    const float largest = decode({0xff, 0x7f, 0xff, 0xff}, Processor::dec);
    EXPECT_TRUE(std::isfinite(largest));
    EXPECT_NEAR(largest, 1.7014118e38f, 1e32f);
}

TEST(C3dNumbers, EncodeDecodeRoundTripsEveryFormat) {
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-120, 120);
    for (Processor p : {Processor::intel, Processor::dec, Processor::mips}) {
        for (int i = 0; i < 5000; ++i) {
            const float v = std::ldexp(mantissa(rng), exponent(rng));
            unsigned char b[4];
            c3d::encode_f32(v, p, b);
            ASSERT_EQ(c3d::decode_f32(b, p), v) << c3d::processor_name(p) << " " << v;
        }
        for (int v : {-32768, -1, 0, 1, 12345, 32767}) {
            unsigned char b[2];
            c3d::encode_i16(static_cast<std::int16_t>(v), p, b);
            EXPECT_EQ(c3d::decode_i16(b, p), v);
        }
    }
    unsigned char b[4];
    c3d::encode_f32(std::numeric_limits<float>::quiet_NaN(), Processor::dec, b);
    EXPECT_TRUE(std::isnan(c3d::decode_f32(b, Processor::dec)));
    c3d::encode_f32(1e-39f, Processor::dec, b);  // below the smallest F-float
    EXPECT_EQ(c3d::decode_f32(b, Processor::dec), 0.0f);
}

TEST(C3dNumbers, BytesRefusesReadsPastTheEnd) {
    const std::string data("\x01\x02\x03", 3);
    const c3d::Bytes bytes(data, "probe.c3d");
    EXPECT_EQ(bytes.u8(2, "x"), 3);
    try {
        (void)bytes.i16(2, Processor::intel, "the frame count");
        FAIL() << "expected ParseError";
    } catch (const ParseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("probe.c3d"), std::string::npos) << m;
        EXPECT_NE(m.find("byte 2"), std::string::npos) << m;
        EXPECT_NE(m.find("the frame count"), std::string::npos) << m;
    }
    EXPECT_THROW((void)bytes.text(1, std::size_t(-1), "huge"), ParseError);
}
