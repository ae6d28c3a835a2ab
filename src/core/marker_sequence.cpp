#include "huecap/marker_sequence.hpp"

namespace huecap {

int MarkerSequence::find(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    return -1;
}

void MarkerSequence::resize(int frames) {
    positions.assign(static_cast<std::size_t>(frames) * names.size(), missing_position());
    if (!residuals.empty()) residuals.assign(positions.size(), kMissing);
}

int MarkerSequence::missing_count(int marker) const {
    int n = 0;
    for (int f = 0; f < frame_count(); ++f) n += is_missing(f, marker) ? 1 : 0;
    return n;
}

}  // namespace huecap
