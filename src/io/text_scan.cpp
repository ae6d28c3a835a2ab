#include "text_scan.hpp"

#include <type_traits>

#include <cctype>
#include <charconv>
#include <cstring>

namespace huecap::io_detail {

bool LineCursor::next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const void* nl = std::memchr(begin, '\n', text_.size() - pos_);
    std::size_t len;
    if (nl) {
        len = static_cast<std::size_t>(static_cast<const char*>(nl) - begin);
        pos_ += len + 1;
        terminated_ = true;
    } else {
        len = text_.size() - pos_;
        pos_ = text_.size();
        terminated_ = false;
    }
    if (len > 0 && begin[len - 1] == '\r') --len;
    line = std::string_view(begin, len);
    ++line_;
    return true;
}

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }
}  // namespace

std::string_view trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b])) ++b;
    while (e > b && is_space(s[e - 1])) --e;
    return s.substr(b, e - b);
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

bool starts_with_nocase(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() && equals_nocase(s.substr(0, prefix.size()), prefix);
}

bool equals_nocase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return out;
}

void split_on(std::string_view line, char separator, std::vector<std::string_view>& cells) {
    cells.clear();
    std::size_t start = 0;
    while (true) {
        const std::size_t end = line.find(separator, start);
        if (end == std::string_view::npos) {
            cells.push_back(trim(line.substr(start)));
            return;
        }
        cells.push_back(trim(line.substr(start, end - start)));
        start = end + 1;
    }
}

void split_whitespace(std::string_view line, std::vector<std::string_view>& cells) {
    cells.clear();
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (i < n) {
        while (i < n && is_space(line[i])) ++i;
        const std::size_t start = i;
        while (i < n && !is_space(line[i])) ++i;
        if (i > start) cells.push_back(line.substr(start, i - start));
    }
}

void split_tabs_or_spaces(std::string_view line, std::vector<std::string_view>& cells) {
    if (line.find('\t') != std::string_view::npos)
        split_on(line, '\t', cells);
    else
        split_whitespace(line, cells);
}

std::from_chars_result parse_decimal(const char* first, const char* last, double& value) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const auto digit = [](char c) { return c >= '0' && c <= '9'; };
    const char* p = first;
    const bool negative = p != last && *p == '-';
    if (negative) ++p;
    if (p == last || !digit(*p)) return std::from_chars(first, last, value);
    unsigned long long mantissa = 0;
    int significant = 0, exponent = 0;
    const auto take = [&](char c) {
        if (mantissa == 0 && c == '0') return true;  // leading zeros are not significant
        if (++significant > 19) return false;
        mantissa = mantissa * 10 + static_cast<unsigned>(c - '0');
        return true;
    };
    for (; p != last && digit(*p); ++p)
        if (!take(*p)) return std::from_chars(first, last, value);
    if (p != last && *p == '.') {
        if (p + 1 == last || !digit(p[1])) return std::from_chars(first, last, value);
        for (++p; p != last && digit(*p); ++p) {
            if (!take(*p)) return std::from_chars(first, last, value);
            --exponent;
        }
    }
    if ((p != last && (*p == 'e' || *p == 'E')) || mantissa > (1ull << 53) || exponent < -22)
        return std::from_chars(first, last, value);
    const double magnitude = static_cast<double>(mantissa) / kPow10[-exponent];
    value = negative ? -magnitude : magnitude;
    return {p, std::errc()};
}

namespace {
// The whole cell as one number; a leading '+' is allowed (from_chars alone refuses it).
template <class T>
bool parse_whole(std::string_view cell, T& value) {
    const char* b = cell.data();
    const char* e = b + cell.size();
    if (b != e && *b == '+') ++b;
    if (b == e) return false;
    std::from_chars_result r;
    if constexpr (std::is_same_v<T, double>)
        r = parse_decimal(b, e, value);
    else
        r = std::from_chars(b, e, value);
    return r.ec == std::errc() && r.ptr == e;
}
}  // namespace

bool parse_double(std::string_view cell, double& value) { return parse_whole(cell, value); }

bool parse_long(std::string_view cell, long& value) { return parse_whole(cell, value); }

std::string excerpt(std::string_view text) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    out.append(text.substr(0, kMax));
    if (text.size() > kMax) out += "...";
    return out + "'";
}

}  // namespace huecap::io_detail
