#include "huecap/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <unistd.h>

#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {
fs::path temporary_name(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    fs::path tmp = target;
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return tmp;
}
}  // namespace

AtomicFile::AtomicFile(fs::path target, bool binary)
    : target_(std::move(target)), temp_(temporary_name(target_)) {
    out_.open(temp_, binary ? std::ios::binary | std::ios::out | std::ios::trunc
                            : std::ios::out | std::ios::trunc);
    if (!out_)
        throw Error("cannot write " + target_.string() + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        out_.close();
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    if (out_.is_open()) {
        out_.flush();
        const bool ok = static_cast<bool>(out_);
        out_.close();
        if (!ok) throw Error("writing " + target_.string() + " failed (disk full?)");
    }
    std::error_code ec;
    fs::rename(temp_, target_, ec);
    if (ec) throw Error("cannot move " + temp_.string() + " to " + target_.string() + ": " + ec.message());
    committed_ = true;
}

void write_file_atomically(const fs::path& target, const std::string& bytes) {
    AtomicFile file(target);
    file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    file.commit();
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw Error("cannot open " + path.string() + ": " + std::strerror(errno));
    // One sized read: copying through a string stream costs tens of ms per MB.
    const std::streamoff size = in.tellg();
    if (size < 0) throw Error("cannot read " + path.string());
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.seekg(0);
    if (!in.read(bytes.data(), size)) throw Error("cannot read " + path.string());
    return bytes;
}

}  // namespace huecap
