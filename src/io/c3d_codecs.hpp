#pragma once
// Inline number codecs for the three C3D processor formats, shared by the public decode_*
// functions and the point-data loop (which instantiates them per processor for speed).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "huecap/io/c3d.hpp"

namespace huecap::c3d::codec {

inline std::uint16_t le16(const unsigned char* b) {
    return static_cast<std::uint16_t>(b[0] | (b[1] << 8));
}
inline std::uint16_t be16(const unsigned char* b) {
    return static_cast<std::uint16_t>((b[0] << 8) | b[1]);
}
inline std::uint32_t le32(const unsigned char* b) {
    return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
           (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}
inline std::uint32_t be32(const unsigned char* b) {
    return (static_cast<std::uint32_t>(b[0]) << 24) | (static_cast<std::uint32_t>(b[1]) << 16) |
           (static_cast<std::uint32_t>(b[2]) << 8) | static_cast<std::uint32_t>(b[3]);
}
inline float ieee_from_bits(std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}
inline std::uint32_t bits_from_ieee(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
}

// VAX F-floating as a 32-bit value: sign bit 31, exponent bits 30..23 (bias 128), 23 mantissa
// bits after a hidden 0.1 (binary). Stored as two little-endian words, the sign word first.
inline std::uint32_t dec_bits(const unsigned char* b) {
    return (static_cast<std::uint32_t>(le16(b)) << 16) | le16(b + 2);
}
inline float dec_value(std::uint32_t bits) {
    const unsigned exponent = (bits >> 23) & 0xffu;
    const bool negative = (bits >> 31) != 0;
    if (exponent == 0)  // zero, or with the sign bit the "reserved operand" (no value)
        return negative ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
    // The same bits as IEEE are 4x the value: lowering the exponent by 2 is exact when the
    // result stays normal, which is every value but the tiniest.
    if (exponent > 2) return ieee_from_bits(bits - (2u << 23));
    const double fraction = 0.5 + static_cast<double>(bits & 0x7fffffu) / 16777216.0;
    const double value = std::ldexp(fraction, static_cast<int>(exponent) - 128);
    return static_cast<float>(negative ? -value : value);
}
inline std::uint32_t dec_encode(float value) {
    if (std::isnan(value)) return 0x80000000u;  // reserved operand
    if (value == 0.0f) return 0;
    int exponent = 0;
    double fraction = std::frexp(std::fabs(static_cast<double>(value)), &exponent);  // [0.5, 1)
    auto mantissa = static_cast<std::uint32_t>(std::lround((fraction - 0.5) * 16777216.0));
    if (mantissa >= (1u << 23)) {  // rounded up to 1.0
        mantissa = 0;
        ++exponent;
    }
    int field = exponent + 128;
    if (field < 1) return 0;  // below the smallest F-float
    if (std::isinf(value) || field > 255) {
        field = 255;
        mantissa = (1u << 23) - 1;
    }
    const std::uint32_t sign = value < 0 ? 0x80000000u : 0u;
    return sign | (static_cast<std::uint32_t>(field) << 23) | mantissa;
}

template <Processor P>
inline std::int16_t i16(const unsigned char* b) {
    return static_cast<std::int16_t>(P == Processor::mips ? be16(b) : le16(b));
}
template <Processor P>
inline float f32(const unsigned char* b) {
    if constexpr (P == Processor::intel) return ieee_from_bits(le32(b));
    else if constexpr (P == Processor::mips) return ieee_from_bits(be32(b));
    else return dec_value(dec_bits(b));
}

}  // namespace huecap::c3d::codec
