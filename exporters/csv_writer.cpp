// huecap's plain CSV (documented in include/huecap/io/csv.hpp): marker positions, or world joint
// positions of a clip, one row per frame, metres, Y up, empty cells for missing samples.
#include <cmath>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "marker_checks.hpp"
#include "text_number.hpp"

namespace huecap {

using export_detail::append_length;
using export_detail::append_number;

namespace {

void append_preamble(std::string& out, const char* what, double rate, const std::vector<std::string>& names) {
    out += "# huecap ";
    out += what;
    out += ": metres, right-handed, Y up; an empty cell is a missing sample\n# rate=";
    append_number(out, rate);
    out += "\nframe,time";
    for (const std::string& name : names) out += ',' + name + "_x," + name + "_y," + name + "_z";
    out += '\n';
}

void append_row_start(std::string& out, int frame_number, double seconds) {
    out += std::to_string(frame_number);
    out += ',';
    append_number(out, seconds);
}

}  // namespace

void write_markers_csv(const MarkerSequence& markers, const std::filesystem::path& path) {
    export_detail::check_markers(markers, ",\r\n", "a comma or line break");
    const int frames = markers.frame_count();
    const int count = markers.marker_count();
    std::string out;
    out.reserve(1024 + static_cast<std::size_t>(frames) * (count * 30 + 20));
    append_preamble(out, "marker positions", markers.rate, markers.names);
    for (int f = 0; f < frames; ++f) {
        append_row_start(out, markers.first_frame + f, f / markers.rate);
        for (int m = 0; m < count; ++m) {
            const Eigen::Vector3f& p = markers.at(f, m);
            const bool missing = !p.allFinite();
            for (int k = 0; k < 3; ++k) {
                out += ',';
                if (!missing) append_length(out, p[k], 1.0);
            }
        }
        out += '\n';
    }
    write_file_atomically(path, out);
}

void write_joints_csv(const Clip& clip, const std::filesystem::path& path) {
    clip.validate();
    if (!(clip.rate > 0) || !std::isfinite(clip.rate)) throw Error("clip has no positive frame rate");
    std::vector<std::string> names;
    for (const Joint& j : clip.skeleton.joints) {
        if (j.name.find_first_of(",\r\n") != std::string::npos)
            throw Error("joint name '" + j.name + "' holds a comma or line break, which CSV cannot store");
        names.push_back(j.name);
    }
    std::string out;
    append_preamble(out, "joint world positions", clip.rate, names);
    std::vector<Eigen::Isometry3d> world;
    for (int f = 0; f < clip.frame_count(); ++f) {
        append_row_start(out, clip.first_frame + f, f / clip.rate);
        world_transforms(clip, f, world);
        for (const Eigen::Isometry3d& t : world)
            for (int k = 0; k < 3; ++k) {
                out += ',';
                append_number(out, t.translation()[k]);
            }
        out += '\n';
    }
    write_file_atomically(path, out);
}

}  // namespace huecap
