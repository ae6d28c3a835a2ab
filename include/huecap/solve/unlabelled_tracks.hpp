#pragma once
// Unlabelled tracks taken back into the gaps of a labelled marker: a capture that loses a
// marker's label after an occlusion (it comes back, but as short unlabelled tracks "*1",
// "*2"...) would otherwise leave that joint without a target for longer than a gap can be
// bridged, and the limb below it free.
//
// The rule, from the take alone: the distances between labelled markers that stay nearly
// constant over the take (knee-ankle, the two hips) are the body's rigid pairs. An unlabelled
// track's run of samples is adopted by a labelled marker when that marker is missing in every
// frame of the run, the run keeps the marker's rigid distances (RMS deviation within
// `max_deviation` spreads of each pair, at least `min_spread_m`), it is not a duplicate of
// another labelled marker in those frames, and no other missing marker fits it better.
#include <string>
#include <vector>

#include "huecap/marker_sequence.hpp"

namespace huecap {

struct UnlabelledTrackOptions {
    bool enabled = true;
    double rigid_spread_m = 0.02;   // a pair is rigid when its distance's spread is below this
    double min_spread_m = 0.015;    // the spread a deviation is measured in, at least
    double max_deviation = 2.5;     // RMS deviation allowed, in spreads
    double duplicate_m = 0.03;      // a run this near another labelled marker is that marker
};

struct AdoptedTrack {
    std::string marker, track;  // the labelled marker and the unlabelled track ("*7")
    int first = 0, last = 0;    // frames (0-based) of the run
};

// Moves the adopted runs into their markers' columns (the unlabelled samples become missing)
// and returns them, in marker then frame order.
std::vector<AdoptedTrack> adopt_unlabelled_tracks(MarkerSequence& markers, const UnlabelledTrackOptions& options = {});

}  // namespace huecap
