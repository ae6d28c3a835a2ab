#pragma once
// Where huecap's shipped data is (skeleton templates, marker sets, marker colours, joint name
// maps): the one lookup every area uses.
#include <filesystem>

namespace huecap {

// The skeletons folder, first of: $HUECAP_SKELETONS; <prefix>/share/huecap/skeletons for an
// installed huecap (prefix = the folder above the running executable's bin/); the source tree's
// skeletons/ for a build tree. Never throws; the caller reports a missing file.
std::filesystem::path skeletons_dir();

}  // namespace huecap
