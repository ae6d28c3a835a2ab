#include "row_log.hpp"

#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap::batch_detail {

std::string row_error_message(const std::filesystem::path& log, const std::string& exit) {
    std::string text;
    try {
        text = read_file(log);
    } catch (const Error&) {
    }
    static const std::string tag = "huecap: error: ";
    std::string error, last;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line, '\n');) {
        const auto cr = line.find_last_of('\r');  // progress bars redraw with \r
        if (cr != std::string::npos) line = line.substr(cr + 1);
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        if (line.rfind("Run with --help", 0) == 0) continue;  // the option parser's footer
        last = line;
        const auto at = line.find(tag);
        if (at != std::string::npos) error = line.substr(at + tag.size());
    }
    if (!error.empty()) return error;
    if (!last.empty()) return exit + ": " + last;
    return exit;
}

}  // namespace huecap::batch_detail
