#pragma once
// Where huecap's shipped data is (skeleton templates, marker sets, marker colours, joint name
// maps): the one lookup every area uses.
#include <filesystem>

namespace huecap {

// The skeletons folder, first of: $HUECAP_SKELETONS; <prefix>/share/huecap/skeletons for an
// installed huecap (install_prefix(): above bin/ or libexec/huecap/); the source tree's
// skeletons/ (a build tree); once that is gone, the configured install prefix's
// share/huecap/skeletons (a user's program linked against the installed library). Never throws;
// the caller reports a missing file.
std::filesystem::path skeletons_dir();

}  // namespace huecap
