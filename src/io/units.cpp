#include "huecap/io/units.hpp"

#include <cctype>
#include <cmath>

#include "huecap/error.hpp"
#include "text_scan.hpp"

namespace huecap {

namespace {
struct UnitName {
    std::string_view name;
    std::string_view canonical;
    double metres;
};
// CMU skeletons are in inches scaled by 0.45 (ASF "length 0.45"): 1 unit = 2.54 cm / 0.45.
constexpr UnitName kUnits[] = {
    {"m", "m", 1.0},           {"metre", "m", 1.0},       {"metres", "m", 1.0},
    {"meter", "m", 1.0},       {"meters", "m", 1.0},      {"cm", "cm", 0.01},
    {"centimetres", "cm", 0.01}, {"centimeters", "cm", 0.01}, {"mm", "mm", 0.001},
    {"millimetres", "mm", 0.001}, {"millimeters", "mm", 0.001}, {"in", "in", 0.0254},
    {"inch", "in", 0.0254},    {"inches", "in", 0.0254},  {"cmu", "cmu", 0.0254 / 0.45},
};

const UnitName* lookup(std::string_view name) {
    name = io_detail::trim(name);
    for (const UnitName& u : kUnits)
        if (io_detail::equals_nocase(name, u.name)) return &u;
    return nullptr;
}
}  // namespace

std::optional<double> metres_per_unit(std::string_view name) {
    if (const UnitName* u = lookup(name)) return u->metres;
    return std::nullopt;
}

std::string_view canonical_unit_name(std::string_view name) {
    if (const UnitName* u = lookup(name)) return u->canonical;
    return {};
}

double parse_length_m(std::string_view text, std::string_view what, std::string_view bare_unit) {
    const std::string_view s = io_detail::trim(text);
    std::size_t split = s.size();  // the unit is the trailing run of letters
    while (split > 0 && std::isalpha(static_cast<unsigned char>(s[split - 1]))) --split;
    const std::string_view unit = split == s.size() ? bare_unit : s.substr(split);
    double value = 0;
    const std::optional<double> per_unit = metres_per_unit(unit);
    if (!io_detail::parse_double(io_detail::trim(s.substr(0, split)), value) || !per_unit || !(value > 0) ||
        !std::isfinite(value))
        throw Error(std::string(what) + " '" + std::string(text) +
                    "': expected a positive length such as 25mm, 2.5cm or 0.025m");
    return value * *per_unit;
}

std::string_view guess_body_unit(double height) {
    for (std::string_view unit : {"m", "cm", "mm", "cmu", "in"}) {
        const double metres = height * *metres_per_unit(unit);
        if (metres >= 0.9 && metres <= 2.3) return unit;
    }
    return {};
}

}  // namespace huecap
