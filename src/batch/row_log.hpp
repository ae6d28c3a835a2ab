#pragma once
// The error a failed row reports, read from its child's log.
#include <filesystem>
#include <string>

namespace huecap::batch_detail {

// The child's last "huecap: error: ..." message; else its last line; with `exit` ("exited with
// status 1", "killed by signal 11 (...)") when it did not say why.
std::string row_error_message(const std::filesystem::path& log, const std::string& exit);

}  // namespace huecap::batch_detail
