#pragma once
// Two same-colour markers merged into one blob (knees passing, a hand over the hip): the blob's
// outline is the outline of two overlapping discs, so it is split by fitting that union.
//
// Every outline point of a union of two discs lies on one of the two circles and outside the
// other, so its distance to the union's edge is min(|p - c1| - r1, |p - c2| - r2). The fit
// minimises the squares of that over the outline (Gauss-Newton, each point on its nearer circle),
// starting from two discs at the ends of the blob's long axis, and is accepted only when it
// explains the outline clearly better than one disc does and describes two markers of one size.
// A partly hidden single marker is told apart by its outline: one circle with one stretch of it
// hidden (the occluder's edge) fits it, while the circle round two merged discs is hidden at
// both waists.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "huecap/detect/blob_measure.hpp"
#include "huecap/detect/disc_fit.hpp"

namespace huecap {

struct MergedSplitOptions {
    int rounds = 12;                  // Gauss-Newton iterations
    double outlier_px = 1.5;          // outline points farther than this from the union are noise
    double max_rms_px = 0.45;         // the union must follow the outline this closely
    // ... and at least this much better than the best single circle (rms ratio), since a slightly
    // oval single marker is fitted by two nearly coincident discs just as well.
    double min_improvement = 2.0;
    double min_radius_ratio = 0.6;    // smaller over larger radius: markers are one physical size
    // Smaller discs are not resolved by their outline: a sliver of a mostly hidden marker two or
    // three pixels wide fits two tiny discs as well as anything.
    double min_radius_px = 2.5;
    // Centres closer than this (in radii of the larger disc) look like one disc: on `huecap demo`'s
    // walk, single markers with a shallow bite out of them (a ball in front) fitted two discs
    // 0.36-0.43 radii apart. Two balls of one size that close in the image sit one behind the
    // other, the far one mostly hidden.
    double min_separation_of_radius = 0.44;
    // A partly hidden single disc (fit_visible_disc, at most two hidden stretches) whose RMS
    // times this is below the union's explains the outline: no split.
    double max_rms_of_single_disc = 1.12;
    double max_area_error = 0.2;      // the union's area against the blob's coverage weight
    // Each disc shows at least this arc of its circle outside the other (at least 150 degrees
    // for two markers of one size); an occluder's straight edge fitted by a second disc does not.
    double min_arc_deg = 140.0;
};

struct MergedSplit {
    bool ok = false;
    std::array<Eigen::Vector2d, 2> centre{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    std::array<double, 2> radius{0.0, 0.0};
    // Each disc's share of the union's area (its own area less half the overlap), so the two
    // shares add up to the blob.
    std::array<double, 2> area{0.0, 0.0};
    double rms_px = 0.0;             // the union's fit to the outline
    double single_rms_px = 0.0;      // the best single circle's; NaN when another test fails first
    std::array<double, 2> arc_deg{0.0, 0.0};  // the arc of each circle the outline follows
};

// Area of the overlap of two discs.
double disc_overlap_area(const Eigen::Vector2d& c1, double r1, const Eigen::Vector2d& c2, double r2);

// The fit on an outline (from ray_outline around the blob's centroid); `centroid`, `major_axis`
// (unit) and `weight` (coverage area, pixels) describe the blob's coverage.
MergedSplit fit_two_discs(const std::vector<OutlinePoint>& outline, const Eigen::Vector2d& centroid,
                          const Eigen::Vector2d& major_axis, double weight, const MergedSplitOptions& options = {});

// fit_two_discs, refused when one partly hidden disc explains the outline (fit_visible_disc
// with one hidden stretch).
MergedSplit split_merged_outline(const std::vector<OutlinePoint>& outline, const Eigen::Vector2d& centroid,
                                 const Eigen::Vector2d& major_axis, double weight, const MergedSplitOptions& options = {});

// The unit direction of the largest second moment of a blob's coverage.
Eigen::Vector2d major_axis(const CoverageSums& sums);

// A step of the detector (after coverage_shape, blob_measure.hpp): the blob's outline from its
// coverage map in `ws` (kMergedOutlineRays rays round its centroid, left in `ws.outline`), then
// split_merged_outline.
MergedSplit split_merged_blob(const BlobWindow& window, const CoverageSums& sums, const CoverageShape& shape,
                              MeasureWorkspace& ws, const MergedSplitOptions& options = {});

}  // namespace huecap
