#pragma once
// The colour table of a colour file, built once and kept in $XDG_CACHE_HOME/huecap (default
// ~/.cache/huecap), one file per table, keyed by everything the table is built from: the
// classes and colour model as read from the colour file, whether it carries wavelength codes,
// and the table code's own version (a hash of src/colour/ taken at configure time). A cache
// file that is truncated, corrupt (checksum), for another key or from other code is rebuilt and
// replaced, never trusted; a cache folder that cannot be written only costs the rebuild.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "huecap/colour/marker_class_lut.hpp"

namespace huecap {

// $XDG_CACHE_HOME/huecap, else $HOME/.cache/huecap; empty when neither variable is set.
std::filesystem::path huecap_cache_dir();

struct CachedMarkerClassLut {
    std::shared_ptr<const MarkerClassLut> lut;
    enum class Source { loaded, built, rebuilt } source = Source::built;
    std::string rebuilt_because;  // with Source::rebuilt: what was wrong with the cache file
    std::filesystem::path file;   // the cache file read or written; empty without a cache folder
};

// The table from `cache_dir` (huecap_cache_dir() when empty), else built (see MarkerClassLut)
// and stored there. `code_version` is the table code's version (tests pass another one to make
// a stale file); empty: this build's. Throws Error only as MarkerClassLut does (bad classes).
CachedMarkerClassLut cached_marker_class_lut(const std::vector<MarkerColourClass>& classes,
                                             const ColourModel& model, bool with_wavelength_codes,
                                             std::filesystem::path cache_dir = {},
                                             const std::string& code_version = {});

}  // namespace huecap
