// Numbers in the text writers: the same text as printf's %.9g (up to a last-digit tie in rare
// products), and float lengths that read back exactly in every unit.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>

#include "../../exporters/text_number.hpp"

namespace {

using huecap::export_detail::append_length;
using huecap::export_detail::append_number;

double parse(const std::string& s) {
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    EXPECT_EQ(r.ptr, s.data() + s.size()) << s;
    return v;
}

TEST(TextNumber, MatchesPrintfG) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
    std::uniform_int_distribution<int> exponent(-7, 11);
    int same = 0, total = 0;
    std::vector<double> values = {1, -1, 0.5, 0.1, 1e-4, 9.9999999996, 99999999.95, 123456789, 1e9, 1e-5,
                                  0.00833333333, 120, -5.4029, 33.333333333333336};
    for (int i = 0; i < 200000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
    for (double v : values) {
        for (int precision : {7, 8, 9}) {
            std::string mine;
            append_number(mine, v, precision);
            char ref[64];
            std::snprintf(ref, sizeof ref, "%.*g", precision, v);
            ++total;
            if (mine == ref) {
                ++same;
                continue;
            }
            // Otherwise only the last digit of a near-tie may differ.
            const double step = std::pow(10.0, std::floor(std::log10(std::abs(v))) - (precision - 1));
            ASSERT_LE(std::abs(parse(mine) - parse(ref)), 1.0001 * step) << mine << " vs " << ref;
        }
    }
    EXPECT_GT(same, total * 0.9999) << same << " of " << total;
    std::string zero;
    append_number(zero, -0.0);
    EXPECT_EQ(zero, "0");
}

TEST(TextNumber, FloatLengthsReadBackExactlyInEveryUnit) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> metres(-5.0f, 5.0f);
    for (double per_metre : {1.0, 100.0, 1000.0}) {
        for (int i = 0; i < 100000; ++i) {
            const float x = i == 0 ? 0.1f : metres(rng);
            std::string text;
            append_length(text, x, per_metre);
            const double back = parse(text) * (1.0 / per_metre);  // as the readers do
            ASSERT_EQ(static_cast<float>(back), x) << text;
        }
    }
}

}  // namespace
