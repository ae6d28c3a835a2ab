#include "text_number.hpp"

#include <charconv>
#include <cmath>

namespace huecap::export_detail {

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10,
                             1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21};

// %.<precision>g for the common case (decimal exponent -4 ... precision-1, where %g prints no
// exponent either), from one scaled integer instead of a general printf: the text writers print
// hundreds of thousands of numbers. false when the value is outside that range.
bool append_plain(std::string& out, double value, int precision) {
    const double a = std::fabs(value);
    if (!(a >= 1e-4) || !(a < kPow10[precision]) || precision > 15) return false;
    int e = 0;  // decimal exponent: 10^e <= a < 10^(e+1)
    if (a >= 1) {
        while (a >= kPow10[e + 1]) ++e;
    } else {
        e = -1;
        while (a * kPow10[-e] < 1) --e;
    }
    // The mantissa: `precision` digits, a * 10^(precision - 1 - e) rounded. A product rounded
    // the wrong side of a power of ten leaves one digit too many or too few: fix e and redo.
    long long m = 0;
    for (int attempt = 0; attempt < 2; ++attempt) {
        const int shift = precision - 1 - e;
        m = std::llround(shift >= 0 ? a * kPow10[shift] : a / kPow10[-shift]);
        if (m >= static_cast<long long>(kPow10[precision])) ++e;
        else if (m < static_cast<long long>(kPow10[precision - 1])) --e;
        else break;
    }
    if (m >= static_cast<long long>(kPow10[precision])) {  // 9.9999999996 rounds to 10.0000000
        m /= 10;
        ++e;
    }
    if (e >= precision || e < -4 || m < static_cast<long long>(kPow10[precision - 1])) return false;
    char digits[24];
    for (int i = precision - 1; i >= 0; --i) {
        digits[i] = static_cast<char>('0' + m % 10);
        m /= 10;
    }
    int last = precision - 1;  // drop trailing zeros of the fraction
    const int integer_digits = e + 1;  // may be <= 0
    while (last >= integer_digits && last > 0 && digits[last] == '0') --last;
    if (value < 0) out += '-';
    if (integer_digits <= 0) {
        out += "0.";
        out.append(static_cast<std::size_t>(-integer_digits), '0');
        out.append(digits, static_cast<std::size_t>(last + 1));
    } else {
        out.append(digits, static_cast<std::size_t>(std::min(last + 1, integer_digits)));
        if (last + 1 > integer_digits) {
            out += '.';
            out.append(digits + integer_digits, static_cast<std::size_t>(last + 1 - integer_digits));
        }
    }
    return true;
}

}  // namespace

void append_number(std::string& out, double value, int precision) {
    if (value == 0) {  // also "-0", which reads back the same but puzzles people
        out += '0';
        return;
    }
    if (append_plain(out, value, precision)) return;
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, precision);
    out.append(buf, r.ptr);
}

void append_length(std::string& out, float metres, double units_per_metre) {
    const double value = static_cast<double>(metres) * units_per_metre;
    // Readers multiply by metres per unit (0.001 for mm), so check the same way.
    const double metres_per_unit = 1.0 / units_per_metre;
    std::string text;
    for (int precision = 7; precision < 9; ++precision) {
        text.clear();
        append_number(text, value, precision);
        double back = 0;
        std::from_chars(text.data(), text.data() + text.size(), back);
        if (static_cast<float>(back * metres_per_unit) == metres) {
            out += text;
            return;
        }
    }
    append_number(out, value, 9);
}

}  // namespace huecap::export_detail
