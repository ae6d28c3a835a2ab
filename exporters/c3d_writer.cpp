// write_c3d: an Intel, float-storage C3D with the POINT group (USED, SCALE, RATE, DATA_START,
// FRAMES, LABELS, DESCRIPTIONS, UNITS, X_SCREEN/Y_SCREEN), Z-up millimetres as labs expect.
// Missing samples are written with residual -1 (and zero coordinates), so they read back as NaN.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/c3d.hpp"
#include "huecap/io/units.hpp"

namespace huecap {

namespace {

using c3d::Processor;
constexpr Processor kProcessor = Processor::intel;
// Float storage (negative); its magnitude is the residual's unit: 0.1 mm, up to 25.5 mm.
constexpr float kScale = -0.1f;
constexpr std::size_t kMaxLabelsPerParameter = 255;

void put_i16(std::string& out, int value) {
    unsigned char b[2];
    c3d::encode_i16(static_cast<std::int16_t>(static_cast<std::uint16_t>(value)), kProcessor, b);
    out.append(reinterpret_cast<const char*>(b), 2);
}

void put_f32(std::string& out, float value) {
    unsigned char b[4];
    c3d::encode_f32(value, kProcessor, b);
    out.append(reinterpret_cast<const char*>(b), 4);
}

// Builds the chain of group and parameter records.
class ParameterChain {
public:
    void group(int id, const std::string& name, const std::string& description) {
        std::string body;
        body += static_cast<char>(description.size());
        body += description;
        record(-id, name, body);
    }
    void integers(int group, const std::string& name, const std::vector<int>& values, bool scalar = false) {
        std::string data;
        for (int v : values) put_i16(data, v);
        parameter(group, name, 2, scalar ? std::vector<int>{} : std::vector<int>{static_cast<int>(values.size())}, data);
    }
    void real(int group, const std::string& name, float value) {
        std::string data;
        put_f32(data, value);
        parameter(group, name, 4, {}, data);
    }
    void text(int group, const std::string& name, const std::string& value) {
        parameter(group, name, -1, {static_cast<int>(value.size())}, value);
    }
    // A column of strings padded to the longest.
    void strings(int group, const std::string& name, const std::vector<std::string>& values) {
        std::size_t width = 1;
        for (const std::string& v : values) width = std::max(width, v.size());
        std::string data;
        for (const std::string& v : values) data += v + std::string(width - v.size(), ' ');
        parameter(group, name, -1, {static_cast<int>(width), static_cast<int>(values.size())}, data);
    }
    // Ends the chain: the last record's pointer becomes 0.
    std::string finish() {
        if (last_pointer_ != std::string::npos) {
            bytes_[last_pointer_] = 0;
            bytes_[last_pointer_ + 1] = 0;
        }
        return bytes_;
    }

private:
    void parameter(int group, const std::string& name, int type, const std::vector<int>& dims, const std::string& data) {
        std::string body;
        body += static_cast<char>(static_cast<signed char>(type));
        body += static_cast<char>(dims.size());
        for (int d : dims) {
            if (d > 255) throw Error("C3D parameter " + name + " would need a dimension of " + std::to_string(d) + " (at most 255)");
            body += static_cast<char>(static_cast<unsigned char>(d));
        }
        body += data;
        body += '\0';  // no description
        record(group, name, body);
    }
    void record(int id, const std::string& name, const std::string& body) {
        bytes_ += static_cast<char>(name.size());
        bytes_ += static_cast<char>(static_cast<signed char>(id));
        bytes_ += name;
        last_pointer_ = bytes_.size();
        put_i16(bytes_, static_cast<int>(2 + body.size()));
        bytes_ += body;
    }

    std::string bytes_;
    std::size_t last_pointer_ = std::string::npos;
};

void pad_to_block(std::string& out) {
    out.resize((out.size() + c3d::kBlockSize - 1) / c3d::kBlockSize * c3d::kBlockSize, '\0');
}

// "LABELS", "LABELS2", ... each holding at most 255 names.
void chunked_strings(ParameterChain& chain, int group, const std::string& name, const std::vector<std::string>& values) {
    for (std::size_t start = 0, part = 1; start < values.size() || part == 1; start += kMaxLabelsPerParameter, ++part) {
        const auto end = std::min(values.size(), start + kMaxLabelsPerParameter);
        chain.strings(group, part == 1 ? name : name + std::to_string(part),
                      std::vector<std::string>(values.begin() + static_cast<long>(start), values.begin() + static_cast<long>(end)));
        if (end == values.size()) break;
    }
}

std::string parameter_section(const MarkerSequence& m, const std::vector<std::string>& names, std::size_t data_block,
                              long long first, long long last) {
    const std::size_t frames = static_cast<std::size_t>(m.frame_count());
    enum { kPoint = 1, kAnalog = 2, kTrial = 3, kManufacturer = 4 };
    ParameterChain chain;
    chain.group(kPoint, "POINT", "3-D point parameters");
    chain.integers(kPoint, "USED", {m.marker_count()}, true);
    chain.real(kPoint, "SCALE", kScale);
    chain.real(kPoint, "RATE", static_cast<float>(m.rate));
    chain.integers(kPoint, "DATA_START", {static_cast<int>(data_block)}, true);
    chain.integers(kPoint, "FRAMES", {static_cast<int>(std::min<std::size_t>(frames, 65535))}, true);
    if (frames > 65535) chain.real(kPoint, "LONG_FRAMES", static_cast<float>(frames));
    chunked_strings(chain, kPoint, "LABELS", names);
    chunked_strings(chain, kPoint, "DESCRIPTIONS", std::vector<std::string>(names.size()));
    chain.text(kPoint, "UNITS", "mm");
    chain.text(kPoint, "X_SCREEN", "+X");
    chain.text(kPoint, "Y_SCREEN", "+Z");
    chain.group(kAnalog, "ANALOG", "Analog data parameters");
    chain.integers(kAnalog, "USED", {0}, true);
    chain.real(kAnalog, "RATE", static_cast<float>(m.rate));
    chain.group(kTrial, "TRIAL", "Frame range of the take");
    chain.integers(kTrial, "ACTUAL_START_FIELD", {static_cast<int>(first & 0xffff), static_cast<int>(first >> 16)});
    chain.integers(kTrial, "ACTUAL_END_FIELD", {static_cast<int>(last & 0xffff), static_cast<int>(last >> 16)});
    chain.group(kManufacturer, "MANUFACTURER", "Software that wrote the file");
    chain.text(kManufacturer, "COMPANY", "huecap");
    chain.text(kManufacturer, "SOFTWARE", "huecap");
    return chain.finish();
}

// Residual in 0.1 mm steps when the sequence carries C3D residuals in a known unit, else 0.
float residual_word(const MarkerSequence& m, std::size_t sample, double residual_mm_per_unit) {
    if (m.residuals.size() != m.positions.size() || residual_mm_per_unit <= 0) return 0.0f;
    const float r = m.residuals[sample];
    if (!std::isfinite(r) || r < 0) return 0.0f;
    return static_cast<float>(std::min(255L, std::lround(r * residual_mm_per_unit / -kScale)));
}

}  // namespace

void write_c3d(const MarkerSequence& markers, const std::filesystem::path& path) {
    const std::string where = "cannot write C3D " + path.string() + ": ";
    if (markers.marker_count() > 65535) throw Error(where + "more than 65535 markers");
    if (!(std::isfinite(markers.rate) && markers.rate > 0)) throw Error(where + "the frame rate must be positive");
    if (markers.positions.size() != static_cast<std::size_t>(markers.frame_count()) * markers.names.size())
        throw Error(where + "positions do not fill whole frames");
    for (const std::string& name : markers.names)
        if (name.size() > 255) throw Error(where + "marker name longer than 255 characters: " + name.substr(0, 40) + "...");
    std::vector<std::string> names = markers.names;
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i].empty()) names[i] = "unlabelled_" + std::to_string(i + 1);
    const MarkerSequence& m = markers;

    const std::size_t frames = static_cast<std::size_t>(m.frame_count());
    const long long first = std::max(1, m.first_frame);  // C3D frames count from 1
    const long long last = first + static_cast<long long>(frames) - 1;
    if (last > 0xffffffffLL) throw Error(where + "frame numbers beyond 2^32");

    // The parameter section's size does not depend on DATA_START's value: build it twice.
    std::string parameters = parameter_section(m, names, 2, first, last);
    const std::size_t parameter_blocks = (parameters.size() + 4 + c3d::kBlockSize - 1) / c3d::kBlockSize;
    if (parameter_blocks > 255) throw Error(where + "too many labels for a C3D parameter section");
    const std::size_t data_block = 2 + parameter_blocks;
    if (data_block > 65535) throw Error(where + "parameter section too large");
    parameters = parameter_section(m, names, data_block, first, last);

    std::string out;
    out.reserve(data_block * c3d::kBlockSize + frames * m.names.size() * 16);
    // Header.
    out += static_cast<char>(2);
    out += static_cast<char>(c3d::kMagic);
    put_i16(out, m.marker_count());
    put_i16(out, 0);  // analog samples per frame, all channels
    put_i16(out, static_cast<int>(std::min(first, 65535LL)));
    put_i16(out, static_cast<int>(std::min(last, 65535LL)));
    put_i16(out, 0);  // maximum interpolation gap
    put_f32(out, kScale);
    put_i16(out, static_cast<int>(data_block));
    put_i16(out, 1);  // analog samples per 3-D frame
    put_f32(out, static_cast<float>(m.rate));
    pad_to_block(out);
    // Parameter section.
    out += static_cast<char>(1);
    out += static_cast<char>(c3d::kMagic);
    out += static_cast<char>(parameter_blocks);
    out += static_cast<char>(static_cast<int>(kProcessor));
    out += parameters;
    pad_to_block(out);
    // Data: internal Y-up metres (X, Y, Z) -> Z-up millimetres (X, -Z, Y).
    const auto unit = metres_per_unit(m.source_units);
    const double residual_mm_per_unit = m.source_format == "c3d" && unit ? *unit * 1000.0 : 0.0;
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t k = 0; k < m.names.size(); ++k) {
            const std::size_t i = f * m.names.size() + k;
            const Eigen::Vector3f& p = m.positions[i];
            if (!p.allFinite()) {
                put_f32(out, 0);
                put_f32(out, 0);
                put_f32(out, 0);
                put_f32(out, -1);
                continue;
            }
            put_f32(out, static_cast<float>(static_cast<double>(p.x()) * 1000.0));
            put_f32(out, static_cast<float>(static_cast<double>(-p.z()) * 1000.0));
            put_f32(out, static_cast<float>(static_cast<double>(p.y()) * 1000.0));
            put_f32(out, residual_word(m, i, residual_mm_per_unit));
        }
    pad_to_block(out);
    write_file_atomically(path, out);
}

}  // namespace huecap
