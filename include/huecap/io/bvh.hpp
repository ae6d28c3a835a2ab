#pragma once
// BVH (Biovision hierarchy) motion files: a joint hierarchy and one line of channel values per
// frame.
//
// Read as written: each joint's CHANNELS list in its own order (any rotation order, any
// mixture of 0 to 6 position and rotation channels per joint), End Sites, `Frame Time`, LF or
// CRLF line ends, tabs or spaces (any run of whitespace), blank lines, a UTF-8 byte order
// mark. Rotation channels compose in the order listed, R = R(first) R(second) R(third) on
// column vectors (as Blender and most readers do). Position channels on a joint replace that joint's OFFSET for the frame, component by component (the
// reading Blender's importer and 6-channel-per-joint data such as Bandai-Namco's need). Position
// channels constant over the take become the joint's offset; varying ones mark it
// `Joint::translates` (a free joint: Bandai-Namco's Hips moves below a still joint_Root).
//
// Units: huecap works in metres, and a BVH file names no unit, so every length (OFFSET,
// End Site, position channels) is multiplied by `scale`, the metres per file unit. The
// default 1 takes file units as metres; CMU files need about 0.05644 ("cmu" in
// metres_per_unit), centimetre files 0.01. `huecap convert --input-units/--input-scale` set it.
//
// Rate: 1 / Frame Time, snapped to the whole number whose frame time printed with the file's
// decimals gives the same text (".0083333" is 120 Hz, not 120.0005 Hz).
//
// The clip's first frame is 1 (BVH does not number frames); the axes are kept (BVH is Y-up).
//
// Errors: ParseError naming the file and line for missing or unbalanced braces, unknown
// keywords or channel names, repeated joint names, wrong CHANNELS counts, non-numeric or
// non-finite values, frames with too few or too many values, and a `Frames:` count the file
// does not hold.
#include <filesystem>
#include <string>
#include <string_view>

#include "huecap/clip.hpp"
#include "huecap/motion_summary.hpp"
#include "huecap/skeleton.hpp"

namespace huecap {

struct BvhReadOptions {
    double scale = 1.0;  // metres per file unit
};

Clip read_bvh(const std::filesystem::path& path, const BvhReadOptions& options = {});
Clip parse_bvh(std::string_view text, const std::string& file_name, const BvhReadOptions& options = {});

// What read_bvh's clip would say of itself (skeleton with offsets and `translates`, rate, frame
// count, translating joints) after the same checks of every line and value, without composing a
// rotation: what `huecap info` prints.
MotionSummary read_bvh_summary(const std::filesystem::path& path, const BvhReadOptions& options = {});
MotionSummary parse_bvh_summary(std::string_view text, const std::string& file_name,
                                const BvhReadOptions& options = {});

// The hierarchy only, as a skeleton template (the MOTION section is not needed nor read): the
// file's OFFSETs, no `translates` flags (read_bvh sets those from the motion).
Skeleton read_bvh_skeleton(const std::filesystem::path& path, const BvhReadOptions& options = {});
Skeleton parse_bvh_skeleton(std::string_view text, const std::string& file_name,
                            const BvhReadOptions& options = {});

}  // namespace huecap
