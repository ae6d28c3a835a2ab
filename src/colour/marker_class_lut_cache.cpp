#include "huecap/colour/marker_class_lut_cache.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#include "huecap/atomic_file.hpp"

#ifndef HUECAP_COLOUR_TABLE_CODE
#error "HUECAP_COLOUR_TABLE_CODE (a hash of src/colour/) is defined by CMakeLists.txt"
#endif

namespace huecap {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'H', 'U', 'E', 'C', 'L', 'U', 'T', '\n'};
constexpr std::uint32_t kFileFormat = 1;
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

// A word-at-a-time checksum of the stored tables, to catch a damaged file.
class Checksum {
public:
    void add(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        std::size_t i = 0;
        for (; i + 8 <= n; i += 8) {
            std::uint64_t w;
            std::memcpy(&w, p + i, 8);
            mix(w);
        }
        for (; i < n; ++i) mix(p[i]);
        mix(n);
    }
    std::uint64_t value() const { return h_ ^ (h_ >> 31); }

private:
    void mix(std::uint64_t w) {
        h_ = (h_ ^ w) * 0x9e3779b97f4a7c15ull;
        h_ ^= h_ >> 29;
    }
    std::uint64_t h_ = 0x243f6a8885a308d3ull;
};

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
        void* data;
        std::size_t size;
    };
    static std::vector<Piece> pieces(MarkerClassLut& t, std::int32_t (&numbers)[6]) {
        std::vector<Piece> p{{t.class_.data(), t.class_.size()},
                             {t.coarse_.data(), t.coarse_.size()},
                             {t.class_of_code_.data(), t.class_of_code_.size()}};
        if (!t.code_.empty()) p.push_back({t.code_.data(), t.code_.size()});
        p.push_back({numbers, sizeof numbers});
        return p;
    }

    static void write(const MarkerClassLut& lut, const std::string& key, const fs::path& file) {
        MarkerClassLut& t = const_cast<MarkerClassLut&>(lut);  // pieces() only reads here
        std::int32_t numbers[6] = {t.min_marker_chroma_,  t.min_code_chroma_,  t.marker_bound_.shift,
                                   t.marker_bound_.offset, t.code_bound_.shift, t.code_bound_.offset};
        const auto parts = pieces(t, numbers);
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

    // The table stored in `file` for `key`, or null with `why` set.
    static std::shared_ptr<const MarkerClassLut> read(const fs::path& file, const std::string& key,
                                                      const std::vector<MarkerColourClass>& classes,
                                                      const ColourModel& model, bool codes, std::string& why) {
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            why = "no cache file";
            return nullptr;
        }
        char magic[sizeof kMagic];
        std::uint32_t format = 0;
        std::uint64_t key_size = 0;
        if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0 ||
            !in.read(reinterpret_cast<char*>(&format), sizeof format) || format != kFileFormat) {
            why = "not a huecap colour table of this format";
            return nullptr;
        }
        if (!in.read(reinterpret_cast<char*>(&key_size), sizeof key_size) || key_size != key.size()) {
            why = "built from other colours or by other code";
            return nullptr;
        }
        std::string stored(key.size(), '\0');
        if (!in.read(stored.data(), static_cast<std::streamsize>(stored.size())) || stored != key) {
            why = "built from other colours or by other code";
            return nullptr;
        }
        auto lut = std::shared_ptr<MarkerClassLut>(new MarkerClassLut());
        MarkerClassLut& t = *lut;
        t.classes_ = classes;
        t.model_ = model;
        t.class_.resize(kFullSize);
        t.coarse_.resize(kCoarseSize);
        t.class_of_code_.resize(256);
        if (codes) t.code_.resize(kFullSize);
        std::int32_t numbers[6] = {};
        const auto parts = pieces(t, numbers);
        std::uint64_t payload = 0, checksum = 0, expected = 0;
        for (const Piece& p : parts) expected += p.size;
        if (!in.read(reinterpret_cast<char*>(&payload), sizeof payload) || payload != expected ||
            !in.read(reinterpret_cast<char*>(&checksum), sizeof checksum)) {
            why = "truncated or of the wrong size";
            return nullptr;
        }
        Checksum sum;
        for (const Piece& p : parts) {
            if (!in.read(static_cast<char*>(p.data), static_cast<std::streamsize>(p.size))) {
                why = "truncated";
                return nullptr;
            }
            sum.add(p.data, p.size);
        }
        if (in.peek() != std::char_traits<char>::eof()) {
            why = "longer than its tables";
            return nullptr;
        }
        if (sum.value() != checksum) {
            why = "corrupt (checksum)";
            return nullptr;
        }
        // Class numbers index the detector's per-class tables: check them all anyway.
        const auto n = static_cast<std::uint8_t>(classes.size());
        const auto bad = [n](const std::vector<std::uint8_t>& v, bool mixed_allowed) {
            for (std::uint8_t c : v)
                if (c >= n && c != MarkerClassLut::kNoClass && !(mixed_allowed && c == MarkerClassLut::kMixedCell))
                    return true;
            return false;
        };
        bool codes_bad = false;
        for (std::uint8_t c : t.code_) codes_bad |= c > MarkerClassLut::kDominantCodes + MarkerClassLut::kComplementaryCodes;
        if (bad(t.class_, false) || bad(t.coarse_, true) || bad(t.class_of_code_, false) || codes_bad ||
            numbers[2] < 1 || numbers[2] > 8 || numbers[4] < 1 || numbers[4] > 8) {
            why = "holds values no table has";
            return nullptr;
        }
        t.min_marker_chroma_ = numbers[0];
        t.min_code_chroma_ = numbers[1];
        t.marker_bound_ = {numbers[2], numbers[3]};
        t.code_bound_ = {numbers[4], numbers[5]};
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
