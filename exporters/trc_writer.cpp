// TRC as OpenSim reads and writes it: tab-separated, five header lines, a blank line, then one
// row per frame; a missing marker is three empty cells.
#include <cmath>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "marker_checks.hpp"
#include "text_number.hpp"

namespace huecap {

using export_detail::append_length;
using export_detail::append_number;

void write_trc(const MarkerSequence& markers, const std::filesystem::path& path) {
    export_detail::check_markers(markers, "\t\r\n", "a tab or line break");
    // Keep the source's unit when TRC can say it; OpenSim's own files are in mm.
    const std::string units =
        markers.source_units == "m" || markers.source_units == "cm" ? markers.source_units : std::string("mm");
    const double per_metre = units == "m" ? 1.0 : units == "cm" ? 100.0 : 1000.0;
    const int frames = markers.frame_count();
    const int count = markers.marker_count();

    std::string out;
    out.reserve(1024 + static_cast<std::size_t>(frames) * (count * 30 + 20));
    out += "PathFileType\t4\t(X/Y/Z)\t";
    out += path.filename().string();
    out += "\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
    std::string rate;
    append_number(rate, markers.rate);
    out += rate + '\t' + rate + '\t' + std::to_string(frames) + '\t' + std::to_string(count) + '\t' + units + '\t' +
           rate + '\t' + std::to_string(markers.first_frame) + '\t' + std::to_string(frames) + '\n';
    out += "Frame#\tTime";
    for (const std::string& name : markers.names) out += '\t' + name + "\t\t";
    out += "\n\t";
    for (int m = 1; m <= count; ++m) {
        const std::string k = std::to_string(m);
        out += "\tX" + k + "\tY" + k + "\tZ" + k;
    }
    out += "\n\n";
    for (int f = 0; f < frames; ++f) {
        out += std::to_string(markers.first_frame + f);
        out += '\t';
        append_number(out, f / markers.rate);
        for (int m = 0; m < count; ++m) {
            const Eigen::Vector3f& p = markers.at(f, m);
            const bool missing = !p.allFinite();
            for (int k = 0; k < 3; ++k) {
                out += '\t';
                if (!missing) append_length(out, p[k], per_metre);
            }
        }
        out += '\n';
    }
    write_file_atomically(path, out);
}

}  // namespace huecap
