// parse_decimal (src/io/text_scan.hpp) must give exactly what std::from_chars gives, value bits
// and end pointer, on every kind of number a motion or marker file holds: its fast path may
// only ever be a shortcut.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../../src/io/text_scan.hpp"

namespace {

using huecap::io_detail::parse_decimal;

void expect_same_as_from_chars(const std::string& text) {
    double ours = 12345.0, theirs = 12345.0;
    const auto a = parse_decimal(text.data(), text.data() + text.size(), ours);
    const auto b = std::from_chars(text.data(), text.data() + text.size(), theirs);
    ASSERT_EQ(a.ec, b.ec) << "'" << text << "'";
    ASSERT_EQ(a.ptr - text.data(), b.ptr - text.data()) << "'" << text << "'";
    if (b.ec == std::errc()) {
        std::uint64_t x, y;
        std::memcpy(&x, &ours, 8);
        std::memcpy(&y, &theirs, 8);
        ASSERT_EQ(x, y) << "'" << text << "': " << ours << " vs " << theirs;
    }
}

TEST(Decimal, EdgeCasesMatchFromChars) {
    for (const char* t : {"0", "-0", "0.0", "-0.000", "5.", "-5.", ".5", "-.5", "1e3", "1E-3", "-1.5e+2", "inf", "-nan",
                          "", "-", ".", "+1", "1.2.3", "12 34", "7\t", "3,5", "9007199254740992", "9007199254740993",
                          "18446744073709551615", "1234567890123456789", "12345678901234567890", "0.1", "0.3",
                          "123456.789012345678901", "1e-400", "0.0000000000000000000001", "0.00000000000000000000001",
                          "00000000000000000000000001.5", "-00.00100", "4503599627370497.5", "2.2250738585072014",
                          "179769313486231570000000000000000000000000000000000", "1x", "-x"})
        expect_same_as_from_chars(t);
}

TEST(Decimal, RandomNumbersAsFilesWriteThemMatchFromChars) {
    std::mt19937_64 rng(20261216);
    std::uniform_int_distribution<int> int_digits(0, 12), frac_digits(0, 12), digit(0, 9), coin(0, 1), exp(-30, 30);
    for (int i = 0; i < 200000; ++i) {
        std::string t = coin(rng) ? "-" : "";
        const int n = int_digits(rng) + 1, f = frac_digits(rng);
        for (int k = 0; k < n; ++k) t += char('0' + digit(rng));
        if (f > 0 || i % 7 == 0) t += '.';
        for (int k = 0; k < f; ++k) t += char('0' + digit(rng));
        if (i % 11 == 0) t += "e" + std::to_string(exp(rng));
        if (i % 5 == 0) t += ' ';
        expect_same_as_from_chars(t);
    }
    // Every double printed the shortest way and with %.9g / %.17g, as writers print them.
    std::uniform_real_distribution<double> value(-2000.0, 2000.0);
    char buffer[64];
    for (int i = 0; i < 100000; ++i) {
        const double v = value(rng) * std::pow(10.0, exp(rng) / 10);
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed);
        if (r.ec == std::errc()) expect_same_as_from_chars(std::string(buffer, r.ptr));
        std::snprintf(buffer, sizeof buffer, "%.6f", v);
        expect_same_as_from_chars(buffer);
        std::snprintf(buffer, sizeof buffer, "%.17g", v);
        expect_same_as_from_chars(buffer);
    }
}

}  // namespace
