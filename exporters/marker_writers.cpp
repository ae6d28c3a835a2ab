#include "huecap/exporters/marker_writers.hpp"

#include "huecap/error.hpp"
#include "huecap/io/read.hpp"

namespace huecap {

void write_markers(const MarkerSequence& markers, const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".trc") return write_trc(markers, path);
    if (ext == ".csv") return write_markers_csv(markers, path);
    if (ext == ".c3d") return write_c3d(markers, path);
    throw Error(path.string() + ": huecap writes markers as .trc, .csv or .c3d");
}

}  // namespace huecap
