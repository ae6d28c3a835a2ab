#pragma once
// A content hash of files, to tell whether a row's inputs changed since its output was made.
// 64 bits over the names' order, sizes and bytes: not cryptographic, but a changed input is
// seen (a collision is a 2^-64 chance), and it reads at memory speed.
#include <filesystem>
#include <string>
#include <vector>

namespace huecap {

// 16 hex digits. A file that cannot be read hashes as "missing:<name>" so the hash differs from
// any readable state; never throws.
std::string hash_files(const std::vector<std::filesystem::path>& files);
// The same hash of a string (16 hex digits).
std::string hash_text(const std::string& text);

}  // namespace huecap
