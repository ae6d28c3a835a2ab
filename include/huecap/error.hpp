#pragma once
// Errors: one exception type for the whole library. Readers throw ParseError with the file and
// the place (line or byte offset) so a user can find what to fix; the CLI turns any Error into
// "huecap: error: ..." and a non-zero exit.
#include <stdexcept>
#include <string>

namespace huecap {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "file: line 12: expected a number, found 'abc'" or "file: byte 512: ...".
class ParseError : public Error {
public:
    ParseError(const std::string& file, const std::string& where, const std::string& what)
        : Error(file + (where.empty() ? "" : ": " + where) + ": " + what) {}
};

inline std::string at_line(long line) { return "line " + std::to_string(line); }
inline std::string at_byte(long long offset) { return "byte " + std::to_string(offset); }

}  // namespace huecap
