// Number decoding and bounds-checked byte access for C3D files.
#include "c3d_codecs.hpp"
#include "huecap/error.hpp"

namespace huecap::c3d {

const char* processor_name(Processor processor) {
    switch (processor) {
        case Processor::intel: return "Intel";
        case Processor::dec: return "DEC";
        case Processor::mips: return "MIPS";
    }
    return "unknown";
}

std::int16_t decode_i16(const unsigned char* bytes, Processor processor) {
    return processor == Processor::mips ? codec::i16<Processor::mips>(bytes)
                                        : codec::i16<Processor::intel>(bytes);
}

std::uint16_t decode_u16(const unsigned char* bytes, Processor processor) {
    return processor == Processor::mips ? codec::be16(bytes) : codec::le16(bytes);
}

float decode_f32(const unsigned char* bytes, Processor processor) {
    switch (processor) {
        case Processor::intel: return codec::f32<Processor::intel>(bytes);
        case Processor::mips: return codec::f32<Processor::mips>(bytes);
        case Processor::dec: return codec::f32<Processor::dec>(bytes);
    }
    return 0.0f;
}

void encode_i16(std::int16_t value, Processor processor, unsigned char* out) {
    const auto u = static_cast<std::uint16_t>(value);
    if (processor == Processor::mips) {
        out[0] = static_cast<unsigned char>(u >> 8);
        out[1] = static_cast<unsigned char>(u & 0xff);
    } else {
        out[0] = static_cast<unsigned char>(u & 0xff);
        out[1] = static_cast<unsigned char>(u >> 8);
    }
}

void encode_f32(float value, Processor processor, unsigned char* out) {
    if (processor == Processor::dec) {
        const std::uint32_t bits = codec::dec_encode(value);
        encode_i16(static_cast<std::int16_t>(bits >> 16), Processor::intel, out);
        encode_i16(static_cast<std::int16_t>(bits & 0xffffu), Processor::intel, out + 2);
        return;
    }
    const std::uint32_t bits = codec::bits_from_ieee(value);
    for (int i = 0; i < 4; ++i) {
        const int shift = processor == Processor::mips ? 24 - 8 * i : 8 * i;
        out[i] = static_cast<unsigned char>((bits >> shift) & 0xffu);
    }
}

void Bytes::fail(std::size_t offset, const std::string& what) const {
    throw ParseError(file_, at_byte(static_cast<long long>(offset)), what);
}

void Bytes::require(std::size_t offset, std::size_t count, const std::string& what) const {
    if (offset > bytes_.size() || count > bytes_.size() - offset)
        fail(offset, "file ends at byte " + std::to_string(bytes_.size()) + ", expected " + what);
}

std::uint8_t Bytes::u8(std::size_t offset, const std::string& what) const {
    require(offset, 1, what);
    return *at(offset);
}

std::int8_t Bytes::i8(std::size_t offset, const std::string& what) const {
    return static_cast<std::int8_t>(u8(offset, what));
}

std::int16_t Bytes::i16(std::size_t offset, Processor p, const std::string& what) const {
    require(offset, 2, what);
    return decode_i16(at(offset), p);
}

std::uint16_t Bytes::u16(std::size_t offset, Processor p, const std::string& what) const {
    require(offset, 2, what);
    return decode_u16(at(offset), p);
}

float Bytes::f32(std::size_t offset, Processor p, const std::string& what) const {
    require(offset, 4, what);
    return decode_f32(at(offset), p);
}

std::string_view Bytes::text(std::size_t offset, std::size_t count, const std::string& what) const {
    require(offset, count, what);
    return bytes_.substr(offset, count);
}

}  // namespace huecap::c3d
