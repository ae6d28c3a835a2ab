#pragma once
// Finds colour markers in one 8-bit BGR image. Built once (classes, options, the 16 MB class
// table, which detectors may share), then called per frame: a call allocates nothing once its
// buffers have grown to the image's needs. One detector per thread (it owns its buffers); give
// them one table with MarkerDetector(other.shared_lut(), options).
//
// Two ways to find centres:
// - `components` (default): connected components (8-connected) of each class mask, from row
//   runs; each centre is the coverage-weighted centroid over the blob and a 2-pixel fringe
//   around it, where a pixel's weight is its estimated marker coverage (its colour unmixed
//   between the local background and the nearest fully-covered marker pixels), so anti-aliased
//   edges count by how much of the pixel the marker covers. A partly hidden marker's centre is
//   the centre of the circle through its visible outline instead. Area, roundness and border limits
//   reject what is not a marker; each blob gets a confidence.
// - `paper`: the paper's method (section 5.1): the mode of the wavelength histogram over each
//   pixel's n x n neighbourhood as its dominant wavelength, then the marker table, steps 1-7,
//   with the eq. 8 distance, the threshold d_thr and the eq. 9 update L = (L + I) / 2.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

#include "huecap/colour/marker_class_lut.hpp"
#include "huecap/detect/blob.hpp"
#include "huecap/detect/merged_blob_split.hpp"
#include "huecap/detect/marker_colours_file.hpp"

namespace huecap {

enum class CentreMethod { components, paper };
CentreMethod centre_method_by_name(const std::string& name);  // "components" or "paper"
const char* centre_method_name(CentreMethod method);

struct DetectorOptions {
    CentreMethod centres = CentreMethod::components;
    double min_area = 4.0;        // class-mask pixels; fewer is noise
    double max_area = 200000.0;   // class-mask pixels; more is a coloured wall, not a marker
    double min_roundness = 0.5;   // sqrt(minor / major second moment); not applied to clipped blobs
    // A blob less round than min_roundness but at least this round that the merged split (below)
    // does not separate, covering at least two discs of merged_split.min_radius_px, is kept as
    // merged (Blob::merged), never as one marker; less round or smaller ones are dropped.
    // min_roundness or above turns it off. (At 0.3 huecap demo's knee flexion RMS went from 1.85
    // to 2.97 deg, at 0.45 to 2.81: the solve took the points of flatter merged blobs into knee
    // gaps.)
    double min_merged_roundness = 0.48;
    int fringe_px = 2;            // how far outside the mask partial coverage is looked for
    // Mean colour difference of the blob from its local background in the opponent plane
    // (8-bit units): below it a "blob" is noise on a surface of nearly the class's hue.
    double min_contrast = 15.0;
    // A blob whose outline dips well inside the circle through the rest of it on this many of
    // 48 rays is a partly hidden marker: its centre and radius come from that circle (see
    // disc_fit.hpp).
    int partial_disc_min_hidden_rays = 3;
    // Only blobs less round than this (or at the image border) are tried: a disc with 2% hidden
    // has roundness 0.97 and its centroid 0.02 radii off, with 5% hidden 0.92 and 0.05 radii.
    double partial_disc_max_roundness = 0.97;
    // A blob less round than this (not at the border) is tried as two merged markers of its
    // colour, split by shape into two discs when the union of two fits (merged_blob_split.hpp);
    // 0 turns splitting off.
    double merged_split_max_roundness = 0.95;
    MergedSplitOptions merged_split;
    // The paper's method.
    int paper_window = 3;                       // n of the n x n neighbourhood (odd)
    double paper_distance_threshold_px = 16.0;  // d_thr: see paper_distance_threshold()
};

// d_thr for the paper's marker table from the rig: half the image distance between two markers
// `marker_spacing_mm` apart at `distance_mm` through focal length `focal_mm` on a sensor of
// `pixels_per_mm` (N / alpha).
double paper_distance_threshold(double marker_spacing_mm, double distance_mm, double focal_mm, double pixels_per_mm);

class MarkerDetector {
public:
    // The class table for the colour set from the colour-table cache, built there the first
    // time (about a second on two cores; marker_class_lut_cache.hpp); with the paper method it
    // also holds the wavelength codes.
    explicit MarkerDetector(const MarkerColourSet& colours, DetectorOptions options = {});
    // Shares an existing table (it must have wavelength codes for the paper method).
    MarkerDetector(std::shared_ptr<const MarkerClassLut> lut, DetectorOptions options = {});

    // Blobs of every class, in row order of their first pixel. Throws huecap::Error unless the
    // image is 8-bit BGR.
    void detect(const cv::Mat& bgr, std::vector<Blob>& blobs);
    std::vector<Blob> detect(const cv::Mat& bgr);
    // The same blobs from an image that is known to hold marker colour only in the flagged tiles
    // of `where` (every pixel of the others fails the table's marker_chroma_bound()); it reads
    // pixels only in those tiles and within fringe_px + 2 of them, so the rest need not be valid
    // (stereo/yuv420_colour_tiles.hpp finds such tiles in video frames). `components` only.
    void detect(const cv::Mat& bgr, const ImageTiles& where, std::vector<Blob>& blobs);

    const MarkerClassLut& lut() const { return *lut_; }
    const std::shared_ptr<const MarkerClassLut>& shared_lut() const { return lut_; }
    const std::vector<MarkerColourClass>& classes() const { return lut_->classes(); }
    const DetectorOptions& options() const { return options_; }

    // A detector's scratch space is its own (not shared): a copy starts with empty buffers.
    MarkerDetector(const MarkerDetector& other);
    MarkerDetector& operator=(const MarkerDetector& other);
    MarkerDetector(MarkerDetector&&) noexcept;
    MarkerDetector& operator=(MarkerDetector&&) noexcept;
    ~MarkerDetector();

private:
    struct Workspace;  // per-frame buffers, reused (marker_detector.cpp)

    void detect_components(const cv::Mat& bgr, const ImageTiles* where, std::vector<Blob>& blobs);
    void detect_paper(const cv::Mat& bgr, std::vector<Blob>& blobs);

    std::shared_ptr<const MarkerClassLut> lut_;
    DetectorOptions options_;
    std::unique_ptr<Workspace> work_;
};

}  // namespace huecap
