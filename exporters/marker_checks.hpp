#pragma once
// What every marker writer checks before it writes anything.
#include <string>

#include "huecap/marker_sequence.hpp"

namespace huecap::export_detail {

// Throws Error when sizes disagree, the rate is not positive, or a name is empty or holds one
// of `forbidden` characters (described as `forbidden_what` in the message).
void check_markers(const MarkerSequence& markers, const std::string& forbidden, const std::string& forbidden_what);

}  // namespace huecap::export_detail
