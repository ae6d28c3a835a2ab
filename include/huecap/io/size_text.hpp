#pragma once
// "WIDTHxHEIGHT" as users write sizes: image sizes (--size 1280x720), chessboards (--board 9x6),
// sensors (--sensor 4.8x3.6mm). The one place huecap reads one.
#include <string>
#include <string_view>

namespace huecap {

struct SizeText {
    double width = 0, height = 0;
    std::string unit;  // a trailing unit name ("mm" in 4.8x3.6mm), empty when none was written
};

// Two positive numbers joined by 'x' or 'X', spaces allowed around them, optionally followed by
// a unit name. Throws Error "<what> '<text>': expected WIDTHxHEIGHT such as <example>".
SizeText parse_size(std::string_view text, std::string_view what, std::string_view example);

// Whole numbers from 1 to `max_each`, no unit ("640x480"). Throws Error as parse_size does.
void parse_whole_size(std::string_view text, std::string_view what, std::string_view example, int max_each,
                      int& width, int& height);

}  // namespace huecap
