#pragma once
// Builds small C3D files byte by byte for the tests: any processor, integer or float storage,
// any parameters. Numbers go through huecap's encoders, which test_c3d_numbers checks against
// hand-made bytes.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "huecap/io/c3d.hpp"

namespace huecap::test {

struct C3dSample {
    float x = 0, y = 0, z = 0;
    int residual_word = 0;  // < 0: no sample
};

struct C3dParameterSpec {
    std::string group, name;
    int type = 2;  // -1 char, 1 byte, 2 int16, 4 float
    std::vector<int> dims;
    std::vector<double> numbers;
    std::vector<std::string> strings;  // type -1: padded to dims[0]
};

class C3dBuilder {
public:
    c3d::Processor processor = c3d::Processor::intel;
    float scale = -1.0f;  // < 0 float storage
    float rate = 100.0f;
    int first_frame = 1;
    int header_points = -1;  // -1: the number of points
    std::vector<std::vector<C3dSample>> frames;  // frames x points
    std::vector<C3dParameterSpec> parameters;

    void add_int(const std::string& group, const std::string& name, int value) {
        parameters.push_back({group, name, 2, {}, {static_cast<double>(value)}, {}});
    }
    void add_float(const std::string& group, const std::string& name, float value) {
        parameters.push_back({group, name, 4, {}, {value}, {}});
    }
    void add_text(const std::string& group, const std::string& name, const std::string& value) {
        parameters.push_back({group, name, -1, {static_cast<int>(value.size())}, {}, {value}});
    }
    void add_strings(const std::string& group, const std::string& name, const std::vector<std::string>& values) {
        std::size_t width = 1;
        for (const auto& v : values) width = std::max(width, v.size());
        parameters.push_back({group, name, -1, {static_cast<int>(width), static_cast<int>(values.size())}, {}, values});
    }

    std::string build() const {
        const std::size_t points = frames.empty() ? 0 : frames.front().size();
        // Parameter section.
        std::vector<std::string> groups;
        for (const auto& p : parameters)
            if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
        std::string records;
        auto record = [&](int id, const std::string& name, const std::string& body) {
            records += static_cast<char>(name.size());
            records += static_cast<char>(static_cast<signed char>(id));
            records += name;
            records += i16(static_cast<int>(2 + body.size()));
            records += body;
        };
        for (std::size_t g = 0; g < groups.size(); ++g) record(-static_cast<int>(g + 1), groups[g], std::string(1, '\0'));
        for (const auto& p : parameters) {
            const int id = static_cast<int>(std::find(groups.begin(), groups.end(), p.group) - groups.begin()) + 1;
            std::string body;
            body += static_cast<char>(static_cast<signed char>(p.type));
            body += static_cast<char>(p.dims.size());
            for (int d : p.dims) body += static_cast<char>(static_cast<unsigned char>(d));
            if (p.type == -1) {
                const std::size_t width = p.dims.empty() ? 1 : static_cast<std::size_t>(p.dims[0]);
                for (const auto& s : p.strings) body += s + std::string(width - s.size(), ' ');
            } else {
                for (double v : p.numbers) {
                    if (p.type == 1) body += static_cast<char>(static_cast<int>(v));
                    else if (p.type == 2) body += i16(static_cast<int>(v));
                    else body += f32(static_cast<float>(v));
                }
            }
            body += '\0';
            record(id, p.name, body);
        }
        records += std::string(2, '\0');  // end marker
        const std::size_t parameter_blocks = (records.size() + 4 + 511) / 512;
        const std::size_t data_block = 2 + parameter_blocks;

        std::string out(512, '\0');
        out[0] = 2;
        out[1] = 0x50;
        auto put = [&](std::size_t at, const std::string& bytes) { out.replace(at, bytes.size(), bytes); };
        put(2, i16(header_points >= 0 ? header_points : static_cast<int>(points)));
        put(6, i16(first_frame));
        put(8, i16(first_frame + static_cast<int>(frames.size()) - 1));
        put(12, f32(scale));
        put(16, i16(static_cast<int>(data_block)));
        put(20, f32(rate));
        std::string section;
        section += static_cast<char>(1);
        section += static_cast<char>(0x50);
        section += static_cast<char>(parameter_blocks);
        section += static_cast<char>(static_cast<int>(processor));
        section += records;
        section.resize(parameter_blocks * 512, '\0');
        out += section;
        for (const auto& frame : frames)
            for (const C3dSample& s : frame) {
                if (scale < 0) {
                    out += f32(s.x) + f32(s.y) + f32(s.z) + f32(static_cast<float>(s.residual_word));
                } else {
                    out += i16(static_cast<int>(std::lround(s.x / scale))) + i16(static_cast<int>(std::lround(s.y / scale))) +
                           i16(static_cast<int>(std::lround(s.z / scale))) + i16(s.residual_word);
                }
            }
        out.resize((out.size() + 511) / 512 * 512, '\0');
        return out;
    }

private:
    std::string i16(int v) const {
        unsigned char b[2];
        c3d::encode_i16(static_cast<std::int16_t>(static_cast<std::uint16_t>(v)), processor, b);
        return std::string(reinterpret_cast<char*>(b), 2);
    }
    std::string f32(float v) const {
        unsigned char b[4];
        c3d::encode_f32(v, processor, b);
        return std::string(reinterpret_cast<char*>(b), 4);
    }
};

}  // namespace huecap::test
