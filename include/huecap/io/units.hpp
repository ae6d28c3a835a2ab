#pragma once
// Length units named in marker files (TRC "Units", CSV "# units=") and on the command line
// (`--input-units` for BVH files, which carry no unit of their own; `--units` for BVH output;
// lengths such as `--square 25mm`): the one place huecap reads a unit name.
#include <optional>
#include <string>
#include <string_view>

namespace huecap {

// Metres per unit: "m"/"metres"/"meters" 1, "cm" 0.01, "mm"/"millimetres"/"millimeters" 0.001,
// "in"/"inch" 0.0254, "cmu" 0.0254 / 0.45 (the CMU ASF/BVH length unit, about 5.64 cm).
// Case-insensitive; nullopt for anything else, so callers refuse unknown units.
std::optional<double> metres_per_unit(std::string_view name);

// The canonical short name ("m", "cm", "mm", "in", "cmu") or empty when unknown.
std::string_view canonical_unit_name(std::string_view name);

// A positive length written with its unit, "25mm", "2.5 cm", "0.025m", "1in" (any name above),
// in metres; a bare number is in `bare_unit`. Throws Error "<what> '<text>': expected a positive
// length such as 25mm, 2.5cm or 0.025m" otherwise.
double parse_length_m(std::string_view text, std::string_view what, std::string_view bare_unit = "mm");

// For files that name no unit (BVH): the unit in which a standing body whose joints span
// `height` file units (toes to head joint) is between 0.9 and 2.3 m tall, trying m, cm, mm,
// cmu and in, in that order; empty when none fits. A hint for the user, never applied silently.
std::string_view guess_body_unit(double height);

}  // namespace huecap
