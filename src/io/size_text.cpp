#include "huecap/io/size_text.hpp"

#include <cctype>
#include <cmath>

#include "huecap/error.hpp"
#include "text_scan.hpp"

namespace huecap {

namespace {

[[noreturn]] void refuse(std::string_view text, std::string_view what, std::string_view example) {
    throw Error(std::string(what) + " '" + std::string(text) + "': expected WIDTHxHEIGHT such as " +
                std::string(example));
}

}  // namespace

SizeText parse_size(std::string_view text, std::string_view what, std::string_view example) {
    std::string_view s = io_detail::trim(text);
    SizeText out;
    std::size_t unit_at = s.size();  // a trailing run of letters other than the separator
    while (unit_at > 0 && std::isalpha(static_cast<unsigned char>(s[unit_at - 1]))) --unit_at;
    out.unit = std::string(s.substr(unit_at));
    s = io_detail::trim(s.substr(0, unit_at));
    const std::size_t x = s.find_first_of("xX");
    if (x == std::string_view::npos || !io_detail::parse_double(io_detail::trim(s.substr(0, x)), out.width) ||
        !io_detail::parse_double(io_detail::trim(s.substr(x + 1)), out.height) || !(out.width > 0) ||
        !(out.height > 0) || !std::isfinite(out.width) || !std::isfinite(out.height))
        refuse(text, what, example);
    return out;
}

void parse_whole_size(std::string_view text, std::string_view what, std::string_view example, int max_each,
                      int& width, int& height) {
    const SizeText s = parse_size(text, what, example);
    if (!s.unit.empty() || s.width != std::floor(s.width) || s.height != std::floor(s.height) || s.width > max_each ||
        s.height > max_each)
        refuse(text, what, example);
    width = static_cast<int>(s.width);
    height = static_cast<int>(s.height);
}

}  // namespace huecap
