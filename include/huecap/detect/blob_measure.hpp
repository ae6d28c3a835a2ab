#pragma once
// The steps by which the marker detector (`components` method) measures one connected
// component of a class mask, each callable and testable alone:
//   1. paint_component_mask     the component's pixels in a window around it
//   2. chessboard_distance      every window pixel's distance to the component
//   3. split_window             deep interior (fully covered), fringe, background ring
//   4. estimate_background      the ring per direction around the blob, its median and noise
//   5. stands_out               the blob differs from its background by more than the noise
//   6. spread_reference_colour  the marker's own colour carried out to each fringe pixel
//   7. weigh_fringe             each fringe pixel's coverage, unmixed from marker and background
//   8. coverage_shape           centroid, roundness and fill of the coverage
//   9. recover_partial_disc     the whole disc behind a partly hidden marker (disc_fit.hpp)
// then marker_confidence. The buffers the steps share are a MeasureWorkspace the caller owns and
// reuses, so a detection allocates nothing once they have grown.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "huecap/colour/marker_class_lut.hpp"
#include "huecap/detect/class_runs.hpp"
#include "huecap/detect/disc_fit.hpp"

namespace huecap {

// One connected component of a class mask: its runs are runs[run_order[first_run + k]] for
// k < run_count.
struct ClassComponent {
    int root = 0, colour_class = 0;
    long count = 0;                      // pixels
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // inclusive bounding box
    int first_run = 0;
    int run_count = 0;
};

// The opponent-colour plane the unmixing works in, q = (R - G, (R + G) / 2 - B), which drops
// brightness: neutral surfaces of any brightness (grey body, shadows, background) sit near q = 0,
// so a marker's coverage is measured against them without modelling their shading.
inline Eigen::Vector2f opponent_chroma(const std::uint8_t* bgr) {
    return Eigen::Vector2f(float(bgr[2]) - float(bgr[1]), 0.5f * (float(bgr[2]) + float(bgr[1])) - float(bgr[0]));
}

// The image window a component is measured in: its box grown by the fringe and two rings of
// background, clipped to the image. Window pixel i is (x0 + i % w, y0 + i / w).
struct BlobWindow {
    int x0 = 0, y0 = 0, w = 0, h = 0;
    int size() const { return w * h; }
    const std::uint8_t* pixel(const cv::Mat& bgr, int i) const { return bgr.ptr<std::uint8_t>(y0 + i / w) + 3 * (x0 + i % w); }
};
// How far a blob's window reaches beyond its component: the fringe, then two rings of background.
constexpr int blob_window_margin(int fringe_px) { return fringe_px + 2; }
BlobWindow blob_window(const ClassComponent& c, int fringe_px, int image_width, int image_height);

// Coverage-weighted sums over pixel centres (image coordinates).
struct CoverageSums {
    double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    void add(double x, double y, double weight) {
        sw += weight;
        sx += weight * x;
        sy += weight * y;
        sxx += weight * x * x;
        syy += weight * y * y;
        sxy += weight * x * y;
    }
};

// Angular bins around a centre (window coordinates), by a pseudo-angle that grows monotonically
// with the true one (no atan2).
struct AngularBins {
    float cx = 0, cy = 0;
    int count = 8;
    int of(float x, float y) const {
        const float dx = x - cx, dy = y - cy, s = std::abs(dx) + std::abs(dy);
        if (s == 0.0f) return 0;
        const float a = dy >= 0 ? (dx >= 0 ? dy / s : 1.0f - dx / s) : (dx < 0 ? 2.0f - dy / s : 3.0f + dx / s);
        return std::min(count - 1, static_cast<int>(a * 0.25f * count));
    }
};

// The local background of a blob: per angular bin the mean ring colour (x, y; z counts the hops
// to the nearest filled bin + 1), the ring's per-channel median and its noise (mean distance from
// that median). `usable` is false without a fringe or with fewer than 8 ring pixels: the blob
// is then weighed by its mask alone.
struct LocalBackground {
    bool usable = false;
    AngularBins bins;
    std::vector<Eigen::Vector3f> bin_q;
    Eigen::Vector2f median = Eigen::Vector2f::Zero();
    float noise = 0.0f;
    Eigen::Vector2f at(int window_index, int window_width) const {
        return at_xy(window_index % window_width, window_index / window_width);
    }
    Eigen::Vector2f at_xy(int x, int y) const {  // window x, y
        const Eigen::Vector3f& b = bin_q[static_cast<std::size_t>(bins.of(float(x), float(y)))];
        return {b.x(), b.y()};
    }
};

// Scratch space of the steps, per window pixel unless said.
struct MeasureWorkspace {
    std::vector<std::uint8_t> mask;      // 0 outside, 1 blob, 2 deep interior
    std::vector<std::uint8_t> distance;  // chessboard distance to the blob (255 beyond)
    std::vector<int> fringe;             // window pixels within the fringe, not deep
    std::vector<std::array<int, 2>> fringe_xy;  // their window x and y (no division per use)
    std::vector<std::array<float, 4>> ring;  // background ring pixels: window x, y, q
    std::vector<Eigen::Vector2f> reference;  // reference marker colour (opponent plane)
    std::vector<std::uint8_t> known;         // pass at which `reference` became known, 0 not yet
    std::vector<int> pending;                // step 6's fringe entries not known yet
    std::vector<float> coverage;             // weight in the centroid
    std::vector<float> scratch;
    std::vector<int> counts;  // step 4's count of ring colours
    std::vector<OutlinePoint> outline;       // the merged-blob split's (kMergedOutlineRays)
    std::vector<OutlinePoint> disc_outline;  // the partial-disc fit's (kDiscOutlineRays)
    LocalBackground background;
};

// 1. mask = 1 on the component's pixels, 0 elsewhere in the window.
void paint_component_mask(const std::vector<ClassRun>& runs, const std::vector<int>& run_order, const ClassComponent& c,
                          const BlobWindow& window, std::vector<std::uint8_t>& mask);

// 2. The chessboard distance of each pixel to the nearest mask pixel (two-pass chamfer, exact for
// this metric), saturating at 255.
void chessboard_distance(const std::vector<std::uint8_t>& mask, int w, int h, std::vector<std::uint8_t>& distance);

// 3. Marks the deep interior (blob pixels whose 8 neighbours are all in the blob) 2 in `mask` and
// adds each to `sums` and `coverage` with weight 1; lists the other pixels within `fringe_px` in
// `fringe`, and the pixels beyond it (up to fringe_px + 2) that no class accepts in `ring`.
// Returns how many pixels are deep.
long split_window(const cv::Mat& bgr, const MarkerClassLut& lut, const BlobWindow& window, int fringe_px,
                  MeasureWorkspace& ws, CoverageSums& sums);

// 4. From `ring`, around the centre of the component's box.
void estimate_background(const ClassComponent& c, const BlobWindow& window, int fringe_px, MeasureWorkspace& ws);

// 5. The blob's mean opponent colour differs from its background on each pixel's side by at
// least max(min_contrast, 2 x the background's noise). True when the background is not usable.
bool stands_out(const cv::Mat& bgr, const BlobWindow& window, const MeasureWorkspace& ws, double min_contrast);

// 6. The marker colour behind each fringe pixel: spread outwards from the deep interior one ring
// per pass as the mean of known neighbours; with no deep pixel, the blob pixel farthest from the
// background median stands for all.
void spread_reference_colour(const cv::Mat& bgr, const BlobWindow& window, int fringe_px, long deep, MeasureWorkspace& ws);

// 7. Adds each fringe pixel with its coverage: unmixed between its reference colour and the
// background on its side, or the ring's median where that explains it better (an object near the
// marker). Blob pixels weigh 1 without a usable background; another marker's pixels are skipped.
void weigh_fringe(const cv::Mat& bgr, const MarkerClassLut& lut, const BlobWindow& window, MeasureWorkspace& ws,
                  CoverageSums& sums);

// 8. The coverage's centroid, roundness sqrt(minor / major second moment; pixels are unit
// squares) and fill (its weight over the area of a filled ellipse with those moments).
struct CoverageShape {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double weight = 0.0;
    double roundness = 0.0;
    double fill = 0.0;
};
CoverageShape coverage_shape(const CoverageSums& sums);

// 9. The circle through the visible outline of a partly hidden blob: when its fit is good and
// at least `min_hidden_rays` of 48 outline rays show a part hidden, the disc's centre, radius and
// the fraction of it that shows; nullopt-like `ok` false otherwise. The outline is traced here,
// or, with `merged_outline_traced` (split_merged_blob has just traced this blob into
// `ws.outline`), taken from every other ray of that one: the same outline.
struct PartialDisc {
    bool ok = false;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius = 0.0;
    double visible_fraction = 1.0;
};
PartialDisc recover_partial_disc(const BlobWindow& window, const CoverageShape& shape, int min_hidden_rays,
                                 MeasureWorkspace& ws, bool merged_outline_traced = false);

// A blob's confidence in [0, 1]: round, filled like a disc, not tiny, and halved at the border.
double marker_confidence(const CoverageShape& shape, long pixels, double min_area, bool clipped);

}  // namespace huecap
