#pragma once
// Marker sets and skeleton templates written back as the JSON documents skeletons/README.md
// describes, so an inferred set can be edited and passed to --markerset / --skeleton. Numbers
// are written to round-trip exactly; reading the text back gives the same set.
#include <filesystem>
#include <string>

#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

std::string marker_set_json(const MarkerSet& set);
std::string skeleton_template_json(const SkeletonTemplate& skeleton);

// Writes `set` to `path` and `skeleton` beside it as <stem>.skeleton.json, which the set names
// as its skeleton (found next to the set when it is read again). Both written atomically.
void write_marker_set_files(const MarkerSet& set, const SkeletonTemplate& skeleton, const std::filesystem::path& path);

}  // namespace huecap
