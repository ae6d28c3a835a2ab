// read_c3d: header -> parameter section -> point selection, units, axes -> point data.
#include <cctype>
#include <climits>
#include <cmath>

#include "c3d_labels.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/units.hpp"
#include "text_scan.hpp"

namespace huecap {

namespace {

using namespace c3d;

// Frame numbers of long takes: two 16-bit words, low word first.
std::optional<long long> trial_field(const ParameterSection& parameters, const char* name) {
    const Parameter* p = parameters.find("TRIAL", name);
    if (!p || p->type != 2 || p->numbers.size() < 2) return std::nullopt;
    const auto word = [](double v) { return static_cast<long long>(static_cast<std::uint16_t>(static_cast<int>(v))); };
    return word(p->numbers[0]) + 65536 * word(p->numbers[1]);
}

struct FrameRange {
    long long first = 1;
    std::size_t count = 0;
};

// The header's 16-bit frame numbers are the reference; TRIAL:ACTUAL_START_FIELD/END_FIELD
// (32-bit) widen them, and take over with POINT:FRAMES / LONG_FRAMES when the header saturated.
FrameRange frame_range(const Header& header, const ParameterSection& parameters) {
    FrameRange range;
    range.first = header.first_frame;
    range.count = header.last_frame >= header.first_frame
                      ? static_cast<std::size_t>(header.last_frame - header.first_frame + 1)
                      : 0;
    const bool saturated = range.count == 0 || header.last_frame == 65535 || header.first_frame == 65535;
    const auto start = trial_field(parameters, "ACTUAL_START_FIELD");
    const auto end = trial_field(parameters, "ACTUAL_END_FIELD");
    if (start && end && *end >= *start && *start >= 1) {
        if (saturated) {
            range.first = *start;
            range.count = static_cast<std::size_t>(*end - *start + 1);
        } else if ((*start & 0xffff) == header.first_frame) {
            range.first = *start;  // the same number, wider; a stale one is ignored
        }
        return range;
    }
    if (saturated) {
        long long frames = 0;
        if (const Parameter* p = parameters.find("POINT", "FRAMES")) frames = p->count_value(0);
        if (const Parameter* p = parameters.find("POINT", "LONG_FRAMES"))
            if (p->number(0) > static_cast<double>(frames) && p->number(0) < 4.3e9)
                frames = static_cast<long long>(p->number(0));
        if (frames > static_cast<long long>(range.count)) range.count = static_cast<std::size_t>(frames);
    }
    return range;
}

// The stated unit as metres per unit and its canonical name; mm when the file says nothing.
std::pair<double, std::string> length_unit(const Bytes& bytes, const ParameterSection& parameters,
                                           std::vector<std::string>& notes) {
    const Parameter* p = parameters.find("POINT", "UNITS");
    const std::string stated(io_detail::trim(p ? p->text() : std::string()));
    if (stated.empty()) {
        notes.push_back("no POINT:UNITS; assumed mm, the C3D convention");
        return {0.001, "mm"};
    }
    const auto factor = metres_per_unit(stated);
    const std::string name(canonical_unit_name(stated));
    if (!factor || name == "cmu")
        bytes.fail(p->offset, "POINT:UNITS is '" + stated + "'; expected mm, cm, m or in");
    return {*factor, name};
}

// The up axis named by POINT:Y_SCREEN ("+Z", "-Z", "+Y" ...), Z when absent or unreadable.
char up_axis(const ParameterSection& parameters, std::vector<std::string>& notes) {
    const Parameter* p = parameters.find("POINT", "Y_SCREEN");
    const std::string s = p ? p->text() : std::string();
    const char axis = s.empty() ? '\0' : static_cast<char>(std::toupper(static_cast<unsigned char>(s.back())));
    if (axis == 'X' || axis == 'Y' || axis == 'Z') return axis;
    notes.push_back(p ? "POINT:Y_SCREEN '" + s + "' names no axis; assumed Z up"
                      : "no POINT:Y_SCREEN; assumed Z up, the C3D convention");
    return 'Z';
}

void set_transform(char up, double metres, PointDecoding& d) {
    // Rows: huecap x, y, z in terms of the file's x, y, z (proper rotations, up -> +Y).
    const double z_up[3][3] = {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
    const double y_up[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double x_up[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    const auto& r = up == 'Y' ? y_up : up == 'X' ? x_up : z_up;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d.transform[i][j] = r[i][j] * metres;
}

}  // namespace

MarkerSequence read_c3d_bytes(std::string_view data, const std::string& name_for_errors,
                              const MarkerReadOptions& options) {
    const Bytes bytes(data, name_for_errors);
    const Header header = read_header(bytes);
    const std::size_t parameter_start = (header.parameter_block - 1) * kBlockSize;

    // The parameter section runs up to the data (or over its stated blocks).
    const std::size_t stated_blocks = bytes.u8(parameter_start + 2, "the parameter block count");
    std::size_t parameter_end = bytes.size();
    if (header.data_block > header.parameter_block) parameter_end = (header.data_block - 1) * kBlockSize;
    else if (stated_blocks > 0) parameter_end = parameter_start + stated_blocks * kBlockSize;
    const ParameterSection parameters = parse_parameters(bytes, parameter_start, parameter_end);

    std::size_t data_block = header.data_block;
    if (data_block == 0)
        if (const Parameter* p = parameters.find("POINT", "DATA_START"))
            data_block = static_cast<std::size_t>(std::max(0LL, p->count_value(0)));
    if (data_block < 2 || data_block == header.parameter_block)
        bytes.fail(16, "expected the data section's block number (2 or more, not the parameter block " +
                           std::to_string(header.parameter_block) + "), found " + std::to_string(data_block));

    long long used = header.point_count;
    if (const Parameter* p = parameters.find("POINT", "USED")) {
        used = p->count_value(used);
        if (header.point_count != 0 && used != header.point_count)
            bytes.fail(p->offset, "POINT:USED is " + std::to_string(used) + " but the header stores " +
                                      std::to_string(header.point_count) + " points per frame");
    }
    if (used < 0 || used > 65535)
        bytes.fail(2, "expected a point count from 0 to 65535, found " + std::to_string(used));

    float scale = header.scale;
    if (const Parameter* p = parameters.find("POINT", "SCALE"); p && !p->numbers.empty())
        scale = static_cast<float>(p->numbers.front());
    if (!std::isfinite(scale) || scale == 0.0f)
        bytes.fail(12, "expected a non-zero point scale (POINT:SCALE or the header's), found " + std::to_string(scale));

    double rate = 0;
    if (const Parameter* p = parameters.find("POINT", "RATE")) rate = p->number(0);
    if (!(std::isfinite(rate) && rate > 0)) rate = header.rate;
    if (!(std::isfinite(rate) && rate > 0 && rate < 1e7))
        bytes.fail(20, "expected a positive frame rate (POINT:RATE or the header's), found " + std::to_string(rate));

    const FrameRange frames = frame_range(header, parameters);
    if (frames.first > INT_MAX)
        bytes.fail(6, "first frame " + std::to_string(frames.first) + " is too large");
    std::vector<std::string> notes = parameters.repairs;
    const auto [metres, unit_name] = length_unit(bytes, parameters, notes);
    const char up = up_axis(parameters, notes);

    PointLayout layout;
    layout.data_start = (data_block - 1) * kBlockSize;
    layout.point_count = static_cast<std::size_t>(used);
    layout.analog_per_frame = static_cast<std::size_t>(header.analog_per_frame);
    layout.frame_count = frames.count;
    layout.is_float = scale < 0;
    layout.scale = scale;
    layout.processor = parameters.processor;

    const PointSelection selection = select_points(parameters, layout.point_count, options);
    PointDecoding decoding;
    decoding.source_points = selection.points;
    decoding.zero_is_missing = options.zero_is_missing;
    set_transform(up, metres, decoding);

    MarkerSequence out;
    out.names = selection.names;
    out.rate = rate;
    out.first_frame = static_cast<int>(frames.first);
    out.source_format = "c3d";
    out.source_units = unit_name;
    out.source_up_axis = std::string(1, up);
    decode_points(bytes, layout, decoding, out);

    if (selection.skipped > 0)
        notes.push_back("left out " + std::to_string(selection.skipped) +
                        " non-marker points (model angles, forces, moments, powers, segment axes ...); "
                        "keep_non_markers keeps them");
    notes.insert(notes.end(), selection.notes.begin(), selection.notes.end());
    if (options.warnings)
        for (const std::string& note : notes) options.warnings->push_back(name_for_errors + ": " + note);
    return out;
}

MarkerSequence read_c3d(const std::filesystem::path& path, const MarkerReadOptions& options) {
    const std::string bytes = read_file(path);
    return read_c3d_bytes(bytes, path.string(), options);
}

}  // namespace huecap
