#pragma once
// Numbers for the text writers (BVH, TRC, CSV): locale-free, written with std::to_chars, and
// precise enough to read back to the same value.
#include <string>

namespace huecap::export_detail {

// %.9g-style: `precision` significant digits, trailing zeros dropped.
void append_number(std::string& out, double value, int precision = 9);

// A float length stored in metres, written in a unit with `units_per_metre` (1, 100, 1000):
// the shortest of 7, 8 or 9 significant digits that a reader (decimal -> double, divided back
// to metres, rounded to float) turns into exactly `metres` again. Nine digits always do.
void append_length(std::string& out, float metres, double units_per_metre);

}  // namespace huecap::export_detail
