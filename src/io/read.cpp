#include "huecap/io/read.hpp"

#include <algorithm>
#include <cctype>

#include "huecap/error.hpp"
#include "huecap/io/builtin_motions.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/c3d.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/trc.hpp"

namespace huecap {

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

bool is_marker_file(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    return ext == ".c3d" || ext == ".trc" || ext == ".csv";
}

bool is_motion_file(const std::filesystem::path& path) { return lower_extension(path) == ".bvh"; }

MarkerSequence read_markers(const std::filesystem::path& path, const MarkerReadOptions& options) {
    const std::string ext = lower_extension(path);
    if (ext == ".c3d") return read_c3d(path, options);
    if (ext == ".trc") return read_trc(path, options.warnings);
    if (ext == ".csv") return read_markers_csv(path, options.warnings);
    throw Error(path.string() + ": not a marker file huecap reads (expected .c3d, .trc or .csv)");
}

Clip read_motion(const std::filesystem::path& path) { return read_motion(path, MotionReadOptions{}); }

Clip read_motion(const std::filesystem::path& path, const MotionReadOptions& options) {
    if (is_builtin_motion_spec(path.string())) return builtin_motion_from_spec(path.string());
    if (lower_extension(path) == ".bvh") return read_bvh(path, BvhReadOptions{options.scale});
    throw Error(path.string() + ": not a file huecap reads (motion: .bvh; markers: .c3d, .trc, .csv)");
}

MotionSummary read_motion_summary(const std::filesystem::path& path, const MotionReadOptions& options) {
    if (!is_builtin_motion_spec(path.string()) && lower_extension(path) == ".bvh")
        return read_bvh_summary(path, BvhReadOptions{options.scale});
    return summarise(read_motion(path, options));
}

}  // namespace huecap
