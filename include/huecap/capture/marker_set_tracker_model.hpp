#pragma once
// The tracker model of a colour-marker set, as huecap capture and huecap demo track it: each
// marker's name, its class in the detector's colour set and where it sits on the set's skeleton
// template standing with the arms hanging down (a T-pose is far from how people stand when a
// take starts, and the tracker labels same-coloured markers by this pose).
#include <string>
#include <vector>

#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/track/tracker_model.hpp"

namespace huecap {

// Throws Error when the set names no skeleton template, a marker has no colour or one `colours`
// does not define, or a marker sits on a joint the template lacks.
TrackerModel tracker_model_from_marker_set(const MarkerSet& set, const MarkerColourSet& colours);

// The set's optional markers (toes on paper15): CaptureSession::result drops them when the actor
// did not wear them.
std::vector<std::string> optional_marker_names(const MarkerSet& set);

}  // namespace huecap
