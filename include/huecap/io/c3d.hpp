#pragma once
// C3D (c3d.org) marker files: the reader, and the format layer it is built from (number
// decoding for the three processor formats, the header, the parameter section, the point
// data), which the C3D writer and the tests reuse.
//
// What the reader does with a file:
// - Intel, DEC (VAX F-float) and MIPS/SGI (big-endian IEEE) files; integer storage (POINT:SCALE
//   > 0, coordinates scaled by it) and float storage (POINT:SCALE < 0, coordinates as stored).
// - POINT:USED points are read; their names come from POINT:LABELS, LABELS2, LABELS3 ... in
//   order, the extra labels beyond USED are ignored; a point without a label is "unlabelled_N",
//   a repeated label gets "_2", "_3". POINT:USED must equal the header's point count (unless
//   that is 0), since the header lays out the data.
// - SUBJECTS:LABEL_PREFIXES ("Male:") are stripped unless options say otherwise (or stripping
//   would make two names equal, as with two subjects wearing the same marker set).
// - Non-marker points are skipped unless keep_non_markers: those listed in POINT:ANGLES, FORCES,
//   MOMENTS, POWERS, SCALARS, REACTIONS (and any list POINT:TYPE_GROUPS names), Vicon's
//   segment-axis points (a full quartet STEMO, STEMA, STEML, STEMP such as PELO PELA PELL PELP)
//   and centre-of-mass points. Kept non-markers are converted like positions.
// - A sample is missing (NaN) when its residual word is negative, when its coordinates are not
//   finite, and with zero_is_missing when it is exactly (0, 0, 0). Residuals are filled in the
//   file's length unit: (residual word & 0xff) * |POINT:SCALE|, NaN when missing.
// - First frame and frame count from the header's 16-bit words; TRIAL:ACTUAL_START_FIELD widens
//   the first frame past 65535 when its low word agrees; when the header saturated (65535) the
//   TRIAL fields, else POINT:FRAMES or POINT:LONG_FRAMES, give the range. The frames must fit
//   in the file.
// - Rate from POINT:RATE, else the header's rate.
// - POINT:UNITS "mm", "cm", "m" (also "in"); absent or blank means mm (the format's convention);
//   anything else is refused.
// - Up axis: the axis named by POINT:Y_SCREEN (the screen's vertical), default Z. Its sign is
//   ignored: Qualisys QTM writes "-Z" for Z-up data with the floor at z = 0. Converted to the
//   internal right-handed Y-up by a rotation: Z-up (x, y, z) -> (x, z, -y), X-up -> (-y, x, z),
//   Y-up unchanged. The writer goes back to Z-up millimetres.
// What was assumed or repaired goes to options.warnings when set ("file: text" lines).
// Every failure is a ParseError naming the file, the byte offset and what was expected; all
// offsets and counts are checked against the file size before anything is allocated.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "huecap/io/read.hpp"
#include "huecap/marker_sequence.hpp"

namespace huecap {

MarkerSequence read_c3d(const std::filesystem::path& path, const MarkerReadOptions& options = {});
// The same from bytes in memory (fuzz tests, archives); `name_for_errors` names it in errors.
MarkerSequence read_c3d_bytes(std::string_view bytes, const std::string& name_for_errors,
                              const MarkerReadOptions& options = {});

namespace c3d {

inline constexpr std::size_t kBlockSize = 512;
inline constexpr std::uint8_t kMagic = 0x50;

// The processor type byte of the parameter section: how every number in the file is stored.
enum class Processor : std::uint8_t { intel = 84, dec = 85, mips = 86 };
const char* processor_name(Processor processor);

// ---- Numbers as each processor stores them (c3d_numbers.cpp) ----
// Integers: Intel and DEC little-endian, MIPS big-endian. Floats: Intel little-endian IEEE,
// MIPS big-endian IEEE, DEC VAX F-floating (two little-endian 16-bit words, high word first,
// exponent bias 128 and a 0.1m mantissa, i.e. four times the IEEE value of the same bits).
std::int16_t decode_i16(const unsigned char* bytes, Processor processor);
std::uint16_t decode_u16(const unsigned char* bytes, Processor processor);
float decode_f32(const unsigned char* bytes, Processor processor);
void encode_i16(std::int16_t value, Processor processor, unsigned char* out);
// DEC: values too small for F-floating become 0, too large become the largest F-float.
void encode_f32(float value, Processor processor, unsigned char* out);

// Bounds-checked reading of a file's bytes; every failure names the file and byte offset.
class Bytes {
public:
    Bytes(std::string_view bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}
    std::size_t size() const { return bytes_.size(); }
    const std::string& file() const { return file_; }
    // Throws ParseError("file: byte N: <what>").
    [[noreturn]] void fail(std::size_t offset, const std::string& what) const;
    // Checks [offset, offset + count) lies inside the file; `what` says what was expected there.
    void require(std::size_t offset, std::size_t count, const std::string& what) const;
    const unsigned char* at(std::size_t offset) const {
        return reinterpret_cast<const unsigned char*>(bytes_.data()) + offset;
    }
    std::uint8_t u8(std::size_t offset, const std::string& what) const;
    std::int8_t i8(std::size_t offset, const std::string& what) const;
    std::int16_t i16(std::size_t offset, Processor p, const std::string& what) const;
    std::uint16_t u16(std::size_t offset, Processor p, const std::string& what) const;
    float f32(std::size_t offset, Processor p, const std::string& what) const;
    std::string_view text(std::size_t offset, std::size_t count, const std::string& what) const;

private:
    std::string_view bytes_;
    std::string file_;
};

// ---- The parameter section (c3d_parameters.cpp) ----
struct Parameter {
    std::string group;        // upper case, as names are case-insensitive
    std::string name;         // upper case
    int type = 0;             // -1 char, 1 byte, 2 int16, 4 float
    std::vector<int> dims;    // empty for a scalar
    std::size_t offset = 0;   // byte offset of the parameter's record, for error messages
    std::vector<double> numbers;       // type 1, 2, 4: every element, first dimension fastest
    std::vector<std::string> strings;  // type -1: one per column of the first dimension, trailing
                                       // blanks and NULs removed (a 1-D array is one string)
    std::string description;

    std::size_t element_count() const;
    // The first number, or `fallback` when there is none.
    double number(double fallback) const { return numbers.empty() ? fallback : numbers.front(); }
    // A 16-bit count stored signed by writers that passed 32767: read as unsigned.
    // `fallback` when there is no number or it is out of any count's range.
    long long count_value(long long fallback) const;
    // Strings joined (a 1-D char parameter), or the first string.
    std::string text() const { return strings.empty() ? std::string() : strings.front(); }
};

struct ParameterSection {
    Processor processor = Processor::intel;
    std::size_t start = 0;         // byte offset of the section
    std::size_t block_count = 0;   // as its header states
    std::vector<Parameter> parameters;
    std::vector<std::string> repairs;  // malformed records survived, "byte N: what"

    // Case-insensitive lookup; nullptr when absent.
    const Parameter* find(std::string_view group, std::string_view name) const;
};

// The processor type byte at the start of the section (start + 3).
Processor read_processor(const Bytes& bytes, std::size_t section_start);
// Parses groups and parameters between `start` and `end` (exclusive). Follows each record's
// pointer to the next one; a description length that overruns the next record is ignored
// (OptiTrack Motive writes such files).
ParameterSection parse_parameters(const Bytes& bytes, std::size_t start, std::size_t end);

// ---- The header (c3d_header.cpp) ----
struct Header {
    std::size_t parameter_block = 0;  // 1-based block of the parameter section
    Processor processor = Processor::intel;
    int point_count = 0;              // 3-D points per frame
    int analog_per_frame = 0;         // analog samples per 3-D frame, all channels
    int first_frame = 0;              // 1-based, 16-bit
    int last_frame = 0;               // 16-bit
    float scale = 0;                  // < 0: float storage
    std::size_t data_block = 0;       // 1-based block of the data section
    int analog_samples_per_frame = 0;
    float rate = 0;
};
Header read_header(const Bytes& bytes);

// ---- The point data (c3d_points.cpp) ----
struct PointLayout {
    std::size_t data_start = 0;        // byte offset of frame 0
    std::size_t point_count = 0;       // points stored per frame
    std::size_t analog_per_frame = 0;  // analog values stored after the points of each frame
    std::size_t frame_count = 0;
    bool is_float = false;
    float scale = 1;                   // integer storage: coordinate = word * scale
    Processor processor = Processor::intel;

    std::size_t word_size() const { return is_float ? 4 : 2; }
    std::size_t frame_bytes() const { return (4 * point_count + analog_per_frame) * word_size(); }
};

// Where each kept point goes, and how a stored sample becomes a huecap position.
struct PointDecoding {
    std::vector<std::size_t> source_points;  // stored point index of each output marker
    double transform[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // file units & axes -> metres, Y-up
    bool zero_is_missing = false;
};

// Checks the layout fits in the file (a ParseError naming the frame where the file ends
// otherwise), then fills out.positions and out.residuals (names must already be set).
void decode_points(const Bytes& bytes, const PointLayout& layout, const PointDecoding& decoding,
                   MarkerSequence& out);

}  // namespace c3d
}  // namespace huecap
