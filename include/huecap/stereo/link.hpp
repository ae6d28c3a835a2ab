#pragma once
// The link table (paper Table 4): which left blob goes with which right blob, and the 3-D point
// each pair gives.
#include <vector>

#include "huecap/detect/blob.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/stereo/triangulate.hpp"

namespace huecap {

enum class LinkMethod {
    optimal,       // one global minimum-cost assignment per colour class (the default)
    paper_greedy,  // the paper's: each left blob in turn takes the nearest free right blob
};

struct LinkOptions {
    LinkMethod method = LinkMethod::optimal;
    // Rectified rows of a match must agree within this (px).
    double row_tolerance_px = 2.0;
    // Gate on the disparity (px, after the rig's sign): at least min (a point not at infinity),
    // at most max.
    double min_disparity_px = 0.5;
    double max_disparity_px = std::numeric_limits<double>::infinity();
    // Optimal method: matches are also scored by how far their disparity is from the frame's
    // median candidate disparity, in units of this fraction of that median (markers on one
    // actor lie at similar depths; a crossed pairing of two same-colour markers on one row
    // gives one near and one far point).
    double disparity_spread = 0.25;
};

// One row of the link table.
struct StereoLink {
    int left = -1;   // index into the left blobs
    int right = -1;  // index into the right blobs
    int colour_class = -1;
    StereoPoint point;
};

// Pairs blobs of the same colour class one to one, then triangulates each pair. Blobs with a
// negative colour class are ignored. Links are ordered by colour class, then left index.
std::vector<StereoLink> link_blobs(const StereoRig& rig, const std::vector<Blob>& left,
                                   const std::vector<Blob>& right, const LinkOptions& options = {});

}  // namespace huecap
