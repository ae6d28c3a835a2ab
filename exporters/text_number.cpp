#include "text_number.hpp"

#include <charconv>

namespace huecap::export_detail {

void append_number(std::string& out, double value, int precision) {
    if (value == 0) value = 0;  // "-0" reads back the same but puzzles people
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, precision);
    out.append(buf, r.ptr);
}

void append_length(std::string& out, float metres, double units_per_metre) {
    const double value = static_cast<double>(metres) * units_per_metre;
    // Readers multiply by metres per unit (0.001 for mm), so check the same way.
    const double metres_per_unit = 1.0 / units_per_metre;
    char buf[40];
    for (int precision = 7; precision < 9; ++precision) {
        const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, precision);
        double back = 0;
        std::from_chars(buf, r.ptr, back);
        if (static_cast<float>(back * metres_per_unit) == metres) {
            out.append(buf, r.ptr);
            return;
        }
    }
    append_number(out, value, 9);
}

}  // namespace huecap::export_detail
