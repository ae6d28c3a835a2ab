#include "huecap/batch/content_hash.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

namespace huecap {

namespace {

// 64-bit multiply-xorshift mixing over 8-byte words (the finaliser of MurmurHash3's 64-bit
// variant after each word): every input bit reaches every output bit.
class Hasher {
public:
    void add(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (; n >= 8; p += 8, n -= 8) {
            std::uint64_t w;
            std::memcpy(&w, p, 8);
            word(w);
        }
        std::uint64_t tail = 0;
        std::memcpy(&tail, p, n);
        word(tail ^ (std::uint64_t(n) << 56));
    }
    void add(const std::string& s) { add(s.data(), s.size()); }
    std::uint64_t value() const { return mix(h_ ^ count_); }

private:
    static std::uint64_t mix(std::uint64_t x) {
        x ^= x >> 33;
        x *= 0xff51afd7ed558ccdULL;
        x ^= x >> 33;
        x *= 0xc4ceb9fe1a85ec53ULL;
        x ^= x >> 33;
        return x;
    }
    void word(std::uint64_t w) {
        h_ = mix(h_ ^ (w * 0x9e3779b97f4a7c15ULL)) + 0x632be59bd9b4e019ULL;
        ++count_;
    }
    std::uint64_t h_ = 0x84222325cbf29ce4ULL;
    std::uint64_t count_ = 0;
};

std::string hex(std::uint64_t v) {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(v));
    return out;
}

}  // namespace

std::string hash_text(const std::string& text) {
    Hasher h;
    h.add(text);
    return hex(h.value());
}

std::string hash_files(const std::vector<std::filesystem::path>& files) {
    Hasher h;
    std::vector<char> buffer(1 << 20);
    for (const auto& file : files) {
        h.add(file.filename().string());
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            h.add("missing:" + file.string());
            continue;
        }
        std::uint64_t size = 0;
        while (in) {
            in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            const auto got = static_cast<std::size_t>(in.gcount());
            if (got == 0) break;
            h.add(buffer.data(), got);
            size += got;
        }
        h.add(&size, sizeof size);
    }
    return hex(h.value());
}

}  // namespace huecap
