#include "huecap/colour/marker_class_lut_cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "huecap/atomic_file.hpp"

#ifndef HUECAP_COLOUR_TABLE_CODE
#error "HUECAP_COLOUR_TABLE_CODE (a hash of src/colour/) is defined by CMakeLists.txt"
#endif

namespace huecap {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'H', 'U', 'E', 'C', 'L', 'U', 'T', '\n'};
constexpr std::uint32_t kFileFormat = 2;  // 2: the four-lane checksum
constexpr std::size_t kFullSize = std::size_t(1) << 24;
constexpr std::size_t kCoarseSize = std::size_t(1) << 15;

// Everything a table is built from, as bytes: equal keys build equal tables.
class KeyWriter {
public:
    void bytes(const void* p, std::size_t n) { key_.append(static_cast<const char*>(p), n); }
    void number(double v) { bytes(&v, sizeof v); }
    void integer(std::int64_t v) { bytes(&v, sizeof v); }
    void text(const std::string& s) {
        integer(static_cast<std::int64_t>(s.size()));
        bytes(s.data(), s.size());
    }
    void point(const Eigen::Vector2d& p) {
        number(p.x());
        number(p.y());
    }
    std::string take() { return std::move(key_); }

private:
    std::string key_;
};

std::string table_key(const std::vector<MarkerColourClass>& classes, const ColourModel& model, bool codes,
                      const std::string& code_version) {
    KeyWriter k;
    k.text("huecap colour table");
    k.text(code_version);
    k.integer(codes ? 1 : 0);
    k.text(model.primaries.name);
    k.point(model.primaries.red);
    k.point(model.primaries.green);
    k.point(model.primaries.blue);
    k.point(model.primaries.white);
    k.integer(static_cast<std::int64_t>(model.transfer));
    k.integer(static_cast<std::int64_t>(classes.size()));
    for (const MarkerColourClass& c : classes) {  // display_srgb only paints; it is not a table input
        k.text(c.name);
        k.number(c.min_nm);
        k.number(c.max_nm);
        k.integer(c.complementary ? 1 : 0);
        k.number(c.min_purity);
        k.number(c.min_luminance);
    }
    return k.take();
}

// 64-bit FNV-1a: names the cache file after its key.
std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
    return h;
}

// A checksum of the stored tables, to catch a damaged file: four words at a time in four
// independent lanes (a single chain of multiplies took longer than the rest of a capture's
// start-up), folded into one value at the end.
class Checksum {
public:
    void add(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        std::size_t i = 0;
        for (; i + 32 <= n; i += 32)
            for (int lane = 0; lane < 4; ++lane) {
                std::uint64_t w;
                std::memcpy(&w, p + i + 8 * lane, 8);
                mix(h_[lane], w);
            }
        for (; i < n; ++i) mix(h_[0], p[i]);
        mix(h_[0], n);
    }
    std::uint64_t value() const {
        std::uint64_t h = h_[0];
        for (int lane = 1; lane < 4; ++lane) mix(h, h_[lane]);
        return h ^ (h >> 31);
    }

private:
    static void mix(std::uint64_t& h, std::uint64_t w) {
        h = (h ^ w) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
    }
    std::uint64_t h_[4] = {0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull, 0x082efa98ec4e6c89ull};
};

// The smallest of (v[i] - n) mod 256: 16 bytes a step.
std::uint8_t smallest_offset_byte(const std::uint8_t* v, std::size_t count, std::uint8_t n) {
    std::uint8_t least = 255;
    std::size_t i = 0;
#if defined(__SSE2__)
    const __m128i offset = _mm_set1_epi8(static_cast<char>(n));
    __m128i low = _mm_set1_epi8(static_cast<char>(0xFF));
    for (; i + 16 <= count; i += 16)
        low = _mm_min_epu8(low, _mm_sub_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + i)), offset));
    alignas(16) std::uint8_t lanes[16];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), low);
    for (const std::uint8_t b : lanes) least = std::min(least, b);
#endif
    for (; i < count; ++i) least = std::min(least, static_cast<std::uint8_t>(v[i] - n));
    return least;
}

std::string hex(std::uint64_t v) {
    static const char digits[] = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = digits[v & 15];
    return s;
}

}  // namespace

// Reads and writes a MarkerClassLut's tables; the only code that sees its private members.
struct MarkerClassLutStore {
    struct Piece {
        const void* data;
        std::size_t size;
    };
    // The stored pieces in file order.
    static std::vector<Piece> pieces(const std::uint8_t* class_table, const MarkerClassLut& t,
                                     const std::uint8_t* code_table, const std::int32_t (&numbers)[6]) {
        std::vector<Piece> p{{class_table, kFullSize}, {t.coarse_.data(), t.coarse_.size()},
                             {t.class_of_code_.data(), t.class_of_code_.size()}};
        if (code_table) p.push_back({code_table, kFullSize});
        p.push_back({numbers, sizeof numbers});
        return p;
    }

    static void write(const MarkerClassLut& t, const std::string& key, const fs::path& file) {
        const std::int32_t numbers[6] = {t.min_marker_chroma_,  t.min_code_chroma_,  t.marker_bound_.shift,
                                         t.marker_bound_.offset, t.code_bound_.shift, t.code_bound_.offset};
        const auto parts = pieces(t.class_data_, t, t.code_data_, numbers);
        Checksum sum;
        std::uint64_t payload = 0;
        for (const Piece& p : parts) {
            sum.add(p.data, p.size);
            payload += p.size;
        }
        const std::uint64_t key_size = key.size(), checksum = sum.value();
        AtomicFile out(file);
        std::ofstream& s = out.stream();
        s.write(kMagic, sizeof kMagic);
        s.write(reinterpret_cast<const char*>(&kFileFormat), sizeof kFileFormat);
        s.write(reinterpret_cast<const char*>(&key_size), sizeof key_size);
        s.write(key.data(), static_cast<std::streamsize>(key.size()));
        s.write(reinterpret_cast<const char*>(&payload), sizeof payload);
        s.write(reinterpret_cast<const char*>(&checksum), sizeof checksum);
        for (const Piece& p : parts) s.write(static_cast<const char*>(p.data), static_cast<std::streamsize>(p.size));
        out.commit();
    }

    // The table stored in `file` for `key`, or null with `why` set. The file is mapped into
    // memory, not read: its two 16 MB tables are used where they lie (no copy, no zeroed buffer
    // to fill), after one pass that checks them.
    static std::shared_ptr<const MarkerClassLut> read(const fs::path& file, const std::string& key,
                                                      const std::vector<MarkerColourClass>& classes,
                                                      const ColourModel& model, bool codes, std::string& why) {
        const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) {
            why = "no cache file";
            return nullptr;
        }
        struct stat st {};
        const bool sized = ::fstat(fd, &st) == 0;
        const auto size = sized ? static_cast<std::size_t>(st.st_size) : 0;
        void* base = size > 0 ? ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : MAP_FAILED;
        ::close(fd);
        if (base == MAP_FAILED) {
            why = size == 0 ? "not a huecap colour table of this format (empty)" : "cannot be mapped";
            return nullptr;
        }
        std::shared_ptr<const void> mapping(base, [size](const void* p) { ::munmap(const_cast<void*>(p), size); });
        const auto* bytes = static_cast<const std::uint8_t*>(base);
        std::size_t at = 0;
        // The next n bytes, or null when the file ends first.
        const auto take = [&](std::size_t n) -> const std::uint8_t* {
            if (size - at < n) return nullptr;
            const std::uint8_t* p = bytes + at;
            at += n;
            return p;
        };
        const auto number = [&](auto& v) {
            const std::uint8_t* p = take(sizeof v);
            if (p) std::memcpy(&v, p, sizeof v);
            return p != nullptr;
        };
        const std::uint8_t* magic = take(sizeof kMagic);
        std::uint32_t format = 0;
        std::uint64_t key_size = 0;
        if (!magic || std::memcmp(magic, kMagic, sizeof kMagic) != 0 || !number(format) || format != kFileFormat) {
            why = "not a huecap colour table of this format";
            return nullptr;
        }
        const std::uint8_t* stored = nullptr;
        if (!number(key_size) || key_size != key.size() || !(stored = take(key.size())) ||
            std::memcmp(stored, key.data(), key.size()) != 0) {
            why = "built from other colours or by other code";
            return nullptr;
        }
        auto lut = std::shared_ptr<MarkerClassLut>(new MarkerClassLut());
        MarkerClassLut& t = *lut;
        t.classes_ = classes;
        t.model_ = model;
        t.coarse_.resize(kCoarseSize);
        t.class_of_code_.resize(256);
        std::uint64_t payload = 0, checksum = 0;
        const std::uint64_t expected = kFullSize * (codes ? 2 : 1) + kCoarseSize + 256 + 6 * sizeof(std::int32_t);
        if (!number(payload) || payload != expected || !number(checksum)) {
            why = "truncated or of the wrong size";
            return nullptr;
        }
        if (size - at < payload) {
            why = "truncated";
            return nullptr;
        }
        if (size - at > payload) {
            why = "longer than its tables";
            return nullptr;
        }
        const std::uint8_t* class_table = take(kFullSize);
        std::memcpy(t.coarse_.data(), take(kCoarseSize), kCoarseSize);
        std::memcpy(t.class_of_code_.data(), take(256), 256);
        const std::uint8_t* code_table = codes ? take(kFullSize) : nullptr;
        std::int32_t numbers[6] = {};
        std::memcpy(numbers, take(sizeof numbers), sizeof numbers);
        Checksum sum;
        for (const Piece& p : pieces(class_table, t, code_table, numbers)) sum.add(p.data, p.size);
        if (sum.value() != checksum) {
            why = "corrupt (checksum)";
            return nullptr;
        }
        // Class numbers index the detector's per-class tables: check them all anyway. A bad
        // value is one in n..254 (n..253 where a cell may be mixed); one unsigned byte compare
        // tells, without branches, so that the 16 MB pass runs at memory speed.
        const auto n = static_cast<std::uint8_t>(classes.size());
        const auto bad = [n](const std::uint8_t* v, std::size_t count, bool mixed_allowed) {
            const auto span = static_cast<std::uint8_t>((mixed_allowed ? MarkerClassLut::kMixedCell : MarkerClassLut::kNoClass) - n);
            return smallest_offset_byte(v, count, n) < span;
        };
        std::uint8_t codes_bad = 0;
        for (std::size_t i = 0; code_table && i < kFullSize; ++i)
            codes_bad |= static_cast<std::uint8_t>(code_table[i] > MarkerClassLut::kDominantCodes + MarkerClassLut::kComplementaryCodes);
        if (bad(class_table, kFullSize, false) || bad(t.coarse_.data(), t.coarse_.size(), true) ||
            bad(t.class_of_code_.data(), t.class_of_code_.size(), false) || codes_bad || numbers[2] < 1 ||
            numbers[2] > 8 || numbers[4] < 1 || numbers[4] > 8) {
            why = "holds values no table has";
            return nullptr;
        }
        t.min_marker_chroma_ = numbers[0];
        t.min_code_chroma_ = numbers[1];
        t.marker_bound_ = {numbers[2], numbers[3]};
        t.code_bound_ = {numbers[4], numbers[5]};
        t.class_data_ = class_table;
        t.code_data_ = code_table;
        t.mapping_ = std::move(mapping);
        t.build_mixed_blocks();
        return lut;
    }
};

fs::path huecap_cache_dir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "huecap";
    if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "huecap";
    return {};
}

CachedMarkerClassLut cached_marker_class_lut(const std::vector<MarkerColourClass>& classes, const ColourModel& model,
                                             bool with_wavelength_codes, fs::path cache_dir,
                                             const std::string& code_version) {
    validate_marker_colours(classes);  // a bad colour file is an error, never a cache question
    if (cache_dir.empty()) cache_dir = huecap_cache_dir();
    const std::string key =
        table_key(classes, model, with_wavelength_codes, code_version.empty() ? HUECAP_COLOUR_TABLE_CODE : code_version);
    CachedMarkerClassLut out;
    if (!cache_dir.empty()) {
        out.file = cache_dir / ("colour-table-" + hex(fnv1a(key)) + ".bin");
        std::error_code ec;
        const bool present = fs::exists(out.file, ec);
        std::string why;
        if (present) {
            out.lut = MarkerClassLutStore::read(out.file, key, classes, model, with_wavelength_codes, why);
            if (out.lut) {
                out.source = CachedMarkerClassLut::Source::loaded;
                return out;
            }
            out.source = CachedMarkerClassLut::Source::rebuilt;
            out.rebuilt_because = why;
        }
    }
    auto lut = std::make_shared<const MarkerClassLut>(classes, model, with_wavelength_codes);
    out.lut = lut;
    if (!out.file.empty()) {
        try {
            std::error_code ec;
            fs::create_directories(out.file.parent_path(), ec);
            MarkerClassLutStore::write(*lut, key, out.file);
        } catch (const std::exception&) {
            out.file.clear();  // a read-only or full cache folder: the table is still good
        }
    }
    return out;
}

}  // namespace huecap
