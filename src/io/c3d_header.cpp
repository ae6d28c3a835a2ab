// The C3D header: the first 512-byte block. Its numbers are stored in the processor format
// named by the parameter section, so that section's first four bytes are read first.
#include "huecap/io/c3d.hpp"

namespace huecap::c3d {

Header read_header(const Bytes& bytes) {
    bytes.require(0, kBlockSize, "a 512-byte C3D header");
    Header h;
    h.parameter_block = bytes.u8(0, "the parameter block number");
    const std::uint8_t magic = bytes.u8(1, "the C3D key byte");
    if (magic != kMagic)
        bytes.fail(1, "expected the C3D key byte 0x50 (80), found " + std::to_string(magic) +
                          ": not a C3D file");
    if (h.parameter_block < 2)
        bytes.fail(0, "expected the parameter section's block number (2 or more), found " +
                          std::to_string(h.parameter_block));
    const std::size_t parameters = (h.parameter_block - 1) * kBlockSize;
    if (parameters + 4 > bytes.size())
        bytes.fail(0, "the parameter section pointer (block " + std::to_string(h.parameter_block) + ", byte " +
                          std::to_string(parameters) + ") lies past the end of the file (" +
                          std::to_string(bytes.size()) + " bytes)");
    h.processor = read_processor(bytes, parameters);
    const Processor p = h.processor;
    h.point_count = bytes.u16(2, p, "the point count");
    h.analog_per_frame = bytes.u16(4, p, "the analog sample count");
    h.first_frame = bytes.u16(6, p, "the first frame");
    h.last_frame = bytes.u16(8, p, "the last frame");
    h.scale = bytes.f32(12, p, "the point scale");
    h.data_block = bytes.u16(16, p, "the data block number");
    h.analog_samples_per_frame = bytes.u16(18, p, "the analog samples per frame");
    h.rate = bytes.f32(20, p, "the frame rate");
    return h;
}

}  // namespace huecap::c3d
