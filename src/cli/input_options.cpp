#include "input_options.hpp"

#include "huecap/error.hpp"
#include "huecap/import/animation.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/io/units.hpp"

namespace huecap::cli {

std::string InputOptions::motion_units() const {
    if (!input_units.empty()) return std::string(canonical_unit_name(input_units));
    if (input_scale > 0) return "x" + std::to_string(input_scale) + " m";
    return {};
}

void add_input_options(CLI::App& command, InputOptions& o) {
    auto* scale = command.add_option("--input-scale", o.input_scale,
                                     "BVH input: metres per file unit (a BVH names no unit; default 1,\n"
                                     "file units taken as metres)")
                      ->check(CLI::PositiveNumber);
    command
        .add_option("--input-units", o.input_units,
                    "BVH input: the file's length unit: m, cm, mm, in, or cmu (CMU's\n"
                    "0.45-inch units, about 5.64 cm)")
        ->check(CLI::IsMember({"m", "cm", "mm", "in", "cmu"}))
        ->excludes(scale);
    command.add_flag("--zero-is-missing", o.zero_is_missing, "C3D input: an exact (0, 0, 0) sample is missing");
    command.add_flag("--keep-non-markers", o.keep_non_markers,
                     "C3D input: keep angle, force, moment and power points (default: markers only)");
    command.add_option("--rate", o.rate,
                       "FBX, glTF, Collada input: frames per second to sample at (default: the rate the file states, "
                       "else its key spacing)")
        ->check(CLI::PositiveNumber);
    command.add_flag("--keep-prefixes", o.keep_prefixes,
                     "C3D input: keep subject prefixes on labels (\"Male:LKNE\"; default: stripped)");
}

LoadedInput load_input(const std::string& path, const InputOptions& o, bool poses) {
    LoadedInput in;
    if (o.rate > 0 && !is_assimp_file(path))
        throw Error("--rate applies to FBX, glTF and Collada input; " + path + " states its own rate");
    if (is_marker_file(path)) {
        if (o.input_scale > 0 || !o.input_units.empty())
            throw Error("--input-scale and --input-units apply to BVH input; " + path +
                        " is a marker file, whose unit huecap reads from the file itself");
        MarkerReadOptions options;
        options.zero_is_missing = o.zero_is_missing;
        options.keep_non_markers = o.keep_non_markers;
        options.strip_prefixes = !o.keep_prefixes;
        options.warnings = &in.warnings;
        in.is_markers = true;
        in.markers = read_markers(path, options);
        return in;
    }
    if (o.zero_is_missing || o.keep_non_markers || o.keep_prefixes)
        throw Error("--zero-is-missing, --keep-non-markers and --keep-prefixes apply to C3D input, not " + path);
    if (is_assimp_file(path)) {  // FBX, Collada, glTF/GLB, X, MD5... through assimp (src/import)
        if (o.input_scale > 0 || !o.input_units.empty())
            throw Error("--input-scale and --input-units apply to BVH input; " + path + " carries its own units");
        AnimationImportOptions options;
        options.rate = o.rate;
        options.warnings = &in.warnings;
        in.clip = import_animation(path, options);
        in.motion = summarise(in.clip);
        return in;
    }
    MotionReadOptions options;
    if (!o.input_units.empty()) options.scale = *metres_per_unit(o.input_units);
    if (o.input_scale > 0) options.scale = o.input_scale;
    if (!poses) {
        in.motion = read_motion_summary(path, options);
        return in;
    }
    in.clip = read_motion(path, options);
    in.motion = summarise(in.clip);
    return in;
}

}  // namespace huecap::cli
