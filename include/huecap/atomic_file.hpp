#pragma once
// Writes a file under a temporary name in the same folder and renames it into place on
// commit(), so a failed export never leaves a half-written file behind.
#include <filesystem>
#include <fstream>
#include <string>

namespace huecap {

class AtomicFile {
public:
    // Throws Error when the temporary file cannot be created.
    explicit AtomicFile(std::filesystem::path target, bool binary = true);
    ~AtomicFile();  // removes the temporary file unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ofstream& stream() { return out_; }
    // For libraries that write by name themselves (video writers): write here, then commit().
    const std::filesystem::path& temp_path() const { return temp_; }
    // Flushes, checks for write errors and renames onto the target. Throws Error on failure.
    void commit();

private:
    std::filesystem::path target_;
    std::filesystem::path temp_;
    std::ofstream out_;
    bool committed_ = false;
};

// Whole-file helpers.
void write_file_atomically(const std::filesystem::path& target, const std::string& bytes);
// Reads a whole file; throws Error naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace huecap
