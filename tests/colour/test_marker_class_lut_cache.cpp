// The colour-table cache (marker_class_lut_cache.hpp): a table read back is the table built, and
// every kind of bad cache file (truncated, corrupt, another key, other code, garbage) is
// rebuilt and replaced rather than trusted. Eleven builds of about 0.6 s of CPU each.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>

#include "huecap/colour/marker_class_lut_cache.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;
using Source = CachedMarkerClassLut::Source;

namespace {

std::vector<MarkerColourClass> classes() {
    return {{"red", 600, 700, false, 0.5, 0.004, {220, 20, 20}},
            {"green", 525, 560, false, 0.35, 0.004, {20, 190, 40}},
            {"magenta", 535, 560, true, 0.35, 0.004, {210, 0, 210}}};
}

void expect_same_tables(const MarkerClassLut& a, const MarkerClassLut& b) {
    const std::size_t full = std::size_t(1) << 24;
    EXPECT_EQ(std::memcmp(a.class_table(), b.class_table(), full), 0);
    EXPECT_EQ(std::memcmp(a.coarse_class_table(), b.coarse_class_table(), std::size_t(1) << 15), 0);
    long fast_differs = 0;  // the two-level lookup of the table read back, for every triple
    for (std::uint32_t i = 0; i < full; ++i)
        fast_differs += b.fast_class_of(static_cast<std::uint8_t>(i >> 16), static_cast<std::uint8_t>(i >> 8),
                                        static_cast<std::uint8_t>(i)) != a.class_table()[i];
    EXPECT_EQ(fast_differs, 0);
    ASSERT_EQ(a.has_wavelength_codes(), b.has_wavelength_codes());
    if (a.has_wavelength_codes()) {
        EXPECT_EQ(std::memcmp(a.wavelength_table(), b.wavelength_table(), full), 0);
    }
    for (int c = 0; c < 256; ++c) EXPECT_EQ(a.class_of_code(static_cast<std::uint8_t>(c)), b.class_of_code(static_cast<std::uint8_t>(c)));
    EXPECT_EQ(a.min_marker_chroma(), b.min_marker_chroma());
    EXPECT_EQ(a.min_code_chroma(), b.min_code_chroma());
    EXPECT_EQ(a.marker_chroma_bound().shift, b.marker_chroma_bound().shift);
    EXPECT_EQ(a.marker_chroma_bound().offset, b.marker_chroma_bound().offset);
    EXPECT_EQ(a.code_chroma_bound().shift, b.code_chroma_bound().shift);
    EXPECT_EQ(a.code_chroma_bound().offset, b.code_chroma_bound().offset);
}

// Writes `bytes` over the file at `at` (or appends them with at = -1, or replaces the file with
// them when `replace`).
void damage(const fs::path& file, std::streamoff at, const std::string& bytes, bool replace = false) {
    if (replace) {
        std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
        return;
    }
    if (at < 0) {
        std::ofstream(file, std::ios::binary | std::ios::app) << bytes;
        return;
    }
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(at);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

TEST(MarkerClassLutCache, ReadsBackTheTableItBuilt) {
    const fs::path dir = test::scratch_dir("lut_cache_round_trip");
    for (bool codes : {false, true}) {
        const CachedMarkerClassLut built = cached_marker_class_lut(classes(), ColourModel{}, codes, dir);
        EXPECT_EQ(built.source, Source::built);
        ASSERT_TRUE(fs::exists(built.file)) << built.file;
        EXPECT_EQ(built.file.parent_path(), dir);
        const CachedMarkerClassLut loaded = cached_marker_class_lut(classes(), ColourModel{}, codes, dir);
        EXPECT_EQ(loaded.source, Source::loaded);
        EXPECT_EQ(loaded.file, built.file);
        expect_same_tables(*loaded.lut, *built.lut);
    }
}

TEST(MarkerClassLutCache, AnotherColourSetOrModelIsAnotherTable) {
    const fs::path dir = test::scratch_dir("lut_cache_keys");
    const CachedMarkerClassLut first = cached_marker_class_lut(classes(), ColourModel{}, false, dir);
    auto wider = classes();
    wider[0].min_nm = 595;
    const CachedMarkerClassLut other = cached_marker_class_lut(wider, ColourModel{}, false, dir);
    EXPECT_EQ(other.source, Source::built);
    EXPECT_NE(other.file, first.file);
    const CachedMarkerClassLut ntsc =
        cached_marker_class_lut(classes(), ColourModel{ntsc_primaries(), Transfer::linear}, false, dir);
    EXPECT_EQ(ntsc.source, Source::built);
    EXPECT_NE(ntsc.file, first.file);
    EXPECT_NE(std::memcmp(ntsc.lut->class_table(), first.lut->class_table(), std::size_t(1) << 24), 0);
    auto repainted = classes();  // the display colour is no input of the table
    repainted[0].display_srgb = {1, 2, 3};
    EXPECT_EQ(cached_marker_class_lut(repainted, ColourModel{}, false, dir).source, Source::loaded);
}

TEST(MarkerClassLutCache, RebuildsEveryDamagedOrStaleFile) {
    const fs::path dir = test::scratch_dir("lut_cache_damaged");
    const CachedMarkerClassLut good = cached_marker_class_lut(classes(), ColourModel{}, false, dir);
    ASSERT_EQ(good.source, Source::built);
    const auto size = static_cast<std::streamoff>(fs::file_size(good.file));
    // The same colours stored by other table code, to be found under this build's file name.
    const CachedMarkerClassLut old =
        cached_marker_class_lut(classes(), ColourModel{}, false, test::scratch_dir("lut_cache_old"), "older code");
    struct Damage {
        const char* what;
        std::function<void()> apply;
        const char* because;
    };
    const Damage damages[] = {
        {"cut by one byte", [&] { fs::resize_file(good.file, static_cast<std::uintmax_t>(size - 1)); }, "truncated"},
        {"empty", [&] { fs::resize_file(good.file, 0); }, "not a huecap colour table"},
        {"a class number no table has, mid-table", [&] { damage(good.file, size / 2, "\x07"); }, "corrupt"},
        {"bytes appended", [&] { damage(good.file, -1, "trailing"); }, "longer"},
        {"not a table", [&] { damage(good.file, 0, "not a table at all", true); }, "not a huecap colour table"},
        {"from other code", [&] { fs::copy_file(old.file, good.file, fs::copy_options::overwrite_existing); },
         "other code"},
    };
    for (const Damage& d : damages) {
        SCOPED_TRACE(d.what);
        d.apply();
        const CachedMarkerClassLut again = cached_marker_class_lut(classes(), ColourModel{}, false, dir);
        EXPECT_EQ(again.source, Source::rebuilt);
        EXPECT_NE(again.rebuilt_because.find(d.because), std::string::npos) << again.rebuilt_because;
        expect_same_tables(*again.lut, *good.lut);
        // ... and the damaged file was replaced by a good one.
        EXPECT_EQ(cached_marker_class_lut(classes(), ColourModel{}, false, dir).source, Source::loaded);
    }
}

TEST(MarkerClassLutCache, WorksWithoutAWritableCacheFolder) {
    const fs::path dir = test::scratch_dir("lut_cache_blocked");
    const fs::path blocked = dir / "file_not_folder";
    std::ofstream(blocked) << "x";
    const CachedMarkerClassLut c = cached_marker_class_lut(classes(), ColourModel{}, false, blocked / "huecap");
    EXPECT_EQ(c.source, Source::built);
    EXPECT_TRUE(c.file.empty());
    ASSERT_TRUE(c.lut);
    EXPECT_EQ(c.lut->class_of(255, 0, 0), 0);  // pure red is a red marker
}

TEST(MarkerClassLutCache, FolderFollowsXdgCacheHome) {
    const char* saved = std::getenv("XDG_CACHE_HOME");
    const std::string restore = saved ? saved : "";
    setenv("XDG_CACHE_HOME", "/some/cache", 1);
    EXPECT_EQ(huecap_cache_dir(), fs::path("/some/cache/huecap"));
    unsetenv("XDG_CACHE_HOME");
    if (const char* home = std::getenv("HOME")) {
        EXPECT_EQ(huecap_cache_dir(), fs::path(home) / ".cache" / "huecap");
    }
    if (saved) setenv("XDG_CACHE_HOME", restore.c_str(), 1);
}
