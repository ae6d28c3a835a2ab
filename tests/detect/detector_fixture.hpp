#pragma once
// Shared by the detector tests: the shipped marker colours and one class table (with the
// paper's wavelength codes) built once per test program, and matching of detections to truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "huecap/detect/marker_detector.hpp"
#include "huecap/detect/synthetic_markers.hpp"

namespace huecap::test {

inline const MarkerColourSet& shipped_colours() {
    static const MarkerColourSet set = default_marker_colours();
    return set;
}

inline std::shared_ptr<const MarkerClassLut> shared_lut() {
    static const auto lut = std::make_shared<const MarkerClassLut>(shipped_colours().classes, shipped_colours().model, true);
    return lut;
}

struct Match {
    int truth = -1;  // index into the truth list, -1 for a false marker
    double error_px = 0.0;
};

// Each blob to the nearest unclaimed true marker of its class within `radius_factor` radii
// (and at least 1.5 px) of its exact centre; blobs left over are false markers.
inline std::vector<Match> match_blobs(const std::vector<Blob>& blobs, const std::vector<SyntheticMarkerTruth>& truth,
                                      double radius_factor, std::vector<int>* truth_hit) {
    std::vector<Match> matches(blobs.size());
    std::vector<int> hit(truth.size(), -1);
    for (size_t b = 0; b < blobs.size(); ++b) {
        double best = 1e300;
        int best_t = -1;
        for (size_t t = 0; t < truth.size(); ++t) {
            if (truth[t].colour_class != blobs[b].colour_class || hit[t] >= 0) continue;
            // A clipped marker shows only part of its disc: its blob may be placed at the whole
            // disc's centre (when enough of the outline shows) or at the visible part's centroid.
            double d = (blobs[b].centre - truth[t].centre_px).norm();
            if (truth[t].clipped) d = std::min(d, (blobs[b].centre - truth[t].coverage_centroid_px).norm());
            if (d <= std::max(1.5, radius_factor * truth[t].radius_px) && d < best) {
                best = d;
                best_t = static_cast<int>(t);
            }
        }
        matches[b] = {best_t, best_t >= 0 ? best : 0.0};
        if (best_t >= 0) hit[best_t] = static_cast<int>(b);
    }
    if (truth_hit) *truth_hit = hit;
    return matches;
}

}  // namespace huecap::test
