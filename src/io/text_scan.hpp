#pragma once
// Scanning text files without iostreams: a line cursor over a whole file held in memory,
// field splitting for tab-, space- and comma-separated rows, and locale-free number parsing
// with std::from_chars. Shared by the TRC, CSV and BVH readers.
#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace huecap::io_detail {

// Walks the lines of `text`; accepts LF and CRLF (a trailing '\r' is dropped).
class LineCursor {
public:
    explicit LineCursor(std::string_view text) : text_(text) {}

    // The next line, or false at the end. Line numbers start at 1.
    bool next(std::string_view& line);
    long line_number() const { return line_; }
    // Whether the line last returned was ended by a newline (false: the file stops inside it).
    bool last_line_terminated() const { return terminated_; }
    bool at_end() const { return pos_ >= text_.size(); }
    std::size_t bytes_left() const { return text_.size() - pos_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    long line_ = 0;
    bool terminated_ = true;
};

std::string_view trim(std::string_view s);
bool is_blank(std::string_view s);
bool starts_with_nocase(std::string_view s, std::string_view prefix);
bool equals_nocase(std::string_view a, std::string_view b);
std::string upper(std::string_view s);  // ASCII letters only, as C3D names

// std::from_chars for a double, same value and same end: the common case (an optional '-',
// digits, an optional fraction, at most 19 significant digits, no exponent) by one exact IEEE
// division (both operands exact, so the quotient is the correctly rounded value; Clinger's fast
// path), everything else by std::from_chars. Motion files are mostly such numbers.
std::from_chars_result parse_decimal(const char* first, const char* last, double& value);

// Splits on `separator`, keeping empty cells, each cell trimmed of spaces and tabs.
void split_on(std::string_view line, char separator, std::vector<std::string_view>& cells);
// Splits on runs of spaces and tabs (no empty cells).
void split_whitespace(std::string_view line, std::vector<std::string_view>& cells);
// Tab-separated when the line holds a tab (empty cells kept), else whitespace-separated.
void split_tabs_or_spaces(std::string_view line, std::vector<std::string_view>& cells);

// Whole-cell number parsing: the cell must be a number and nothing else ("+" sign and a
// leading "." allowed, as writers produce them). False otherwise.
bool parse_double(std::string_view cell, double& value);
bool parse_long(std::string_view cell, long& value);

// `text` quoted for an error message, cut to a readable length.
std::string excerpt(std::string_view text);

}  // namespace huecap::io_detail
