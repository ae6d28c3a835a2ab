// Writing bend angles as CSV, next to the root position (the paper's script set both).
#include <cstdio>
#include <string>

#include "huecap/atomic_file.hpp"
#include "huecap/solve/bend_angles.hpp"

namespace huecap {

void write_bend_angles_csv(const BendAngles& a, double rate, int first_frame, const std::filesystem::path& path) {
    std::string out = "frame,time,root_x,root_y,root_z";
    for (const auto& n : a.names) out += "," + n;
    out += "\n";
    char buf[64];
    auto num = [&](double v) {
        std::snprintf(buf, sizeof buf, "%.9g", v);
        out += ',';
        out += buf;
    };
    for (int f = 0; f < a.frames; ++f) {
        out += std::to_string(first_frame + f);
        num(rate > 0 ? f / rate : 0.0);
        for (int c = 0; c < 3; ++c) num(a.root_positions[f][c]);
        for (std::size_t k = 0; k < a.names.size(); ++k) num(a.at(f, static_cast<int>(k)));
        out += "\n";
    }
    write_file_atomically(path, out);
}

}  // namespace huecap
