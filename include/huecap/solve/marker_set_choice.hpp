#pragma once
// Choosing a shipped marker set for a file when the user names none: every set in skeletons/ is
// bound to the file's labels (names compared by key, marker_names.hpp) and the one that defines
// the most joints wins; ties go to the set more of whose markers the file carries.
#include <optional>
#include <string>
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_inference.hpp"
#include "huecap/solve/skeleton_template.hpp"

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

// What a file with no --markerset and no --skeleton is solved with: the best shipped set, or
// when none defines enough joints a skeleton inferred from the markers' motion.
struct AutomaticMarkerSet {
    MarkerSet set;
    SkeletonTemplate skeleton;
    std::string choice;                       // for the report: "matched: ..." or "inferred ..."
    std::optional<MarkerSetFit> fit;          // when a shipped set matched
    std::optional<InferredSkeleton> inferred; // when the skeleton was inferred
};

// Throws Error naming the shipped sets when no set fits and no skeleton can be inferred.
AutomaticMarkerSet choose_or_infer_marker_set(const MarkerSequence& markers);

}  // namespace huecap
