#pragma once
// Reading any supported file by its extension: marker files (.c3d, .trc, .csv) and motion files
// (.bvh). Each format's own reader is in its own header; this is the one the CLI and the
// solver call.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/motion_summary.hpp"

namespace huecap {

struct MarkerReadOptions {
    bool zero_is_missing = false;   // C3D: treat an exact (0, 0, 0) sample as missing
    bool keep_non_markers = false;  // C3D: keep angles, forces, moments, powers, ... points
    bool strip_prefixes = true;     // C3D: strip SUBJECTS:LABEL_PREFIXES ("Male:LKNE" -> "LKNE")
    // When set, readers append what they assumed or repaired (a NumMarkers that disagrees with
    // the names, renamed repeats, ...) as "file: text" lines; `huecap info` prints them.
    std::vector<std::string>* warnings = nullptr;
};

// By extension (case-insensitive): .c3d, .trc, .csv. Throws ParseError / Error.
MarkerSequence read_markers(const std::filesystem::path& path, const MarkerReadOptions& options = {});
struct MotionReadOptions {
    double scale = 1.0;  // metres per file unit: a BVH names no unit (see huecap/io/bvh.hpp)
};

// By extension: .bvh (more formats through assimp later). Throws ParseError / Error.
Clip read_motion(const std::filesystem::path& path);
Clip read_motion(const std::filesystem::path& path, const MotionReadOptions& options);
// What read_motion's clip holds without its poses (a BVH file's rotations are never composed).
MotionSummary read_motion_summary(const std::filesystem::path& path, const MotionReadOptions& options);

// The extension in lower case with its dot (".c3d"), empty when there is none.
std::string lower_extension(const std::filesystem::path& path);
bool is_marker_file(const std::filesystem::path& path);
bool is_motion_file(const std::filesystem::path& path);

}  // namespace huecap
