#pragma once
// Choosing a shipped marker set for a file when the user names none: every set in skeletons/ is
// bound to the file's labels (names compared by key, marker_names.hpp) and the one that defines
// the most joints wins; ties go to the set more of whose markers the file carries.
#include <optional>
#include <string>
#include <vector>

namespace huecap {

struct MarkerSetFit {
    std::string name;
    int joints_defined = 0;   // joints whose formula finds all its markers
    int joints_total = 0;     // joints with a formula
    int markers_found = 0;    // the set's markers present in the file
    int markers_total = 0;
};

// Every shipped set that defines at least one joint, best first.
std::vector<MarkerSetFit> rank_shipped_marker_sets(const std::vector<std::string>& labels);

// The best shipped set when it defines at least `min_joints` joints, else nullopt (then no set
// fits and the skeleton is inferred from the markers' motion).
std::optional<MarkerSetFit> choose_marker_set(const std::vector<std::string>& labels, int min_joints = 4);

}  // namespace huecap
