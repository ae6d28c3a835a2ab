#pragma once
// Length units named in marker files (TRC "Units", CSV "# units=") and on the command line
// (`--input-units` for BVH files, which carry no unit of their own).
#include <optional>
#include <string_view>

namespace huecap {

// Metres per unit: "m"/"metres"/"meters" 1, "cm" 0.01, "mm"/"millimetres"/"millimeters" 0.001,
// "in"/"inch" 0.0254, "cmu" 0.0254 / 0.45 (the CMU ASF/BVH length unit, about 5.64 cm).
// Case-insensitive; nullopt for anything else, so callers refuse unknown units.
std::optional<double> metres_per_unit(std::string_view name);

// The canonical short name ("m", "cm", "mm", "in", "cmu") or empty when unknown.
std::string_view canonical_unit_name(std::string_view name);

}  // namespace huecap
