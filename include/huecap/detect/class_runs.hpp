#pragma once
// First stage of detection: every image row as runs of pixels of one marker class. Neutral areas
// are skipped 5 pixels at a time with a SIMD chroma test (a pixel whose max - min channel
// difference is below the table's brightness-dependent bound cannot be a marker), so the 16 MB
// class table is read only where the image is coloured.
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "huecap/colour/marker_class_lut.hpp"
#include "huecap/image_tiles.hpp"

namespace huecap {

struct ClassRun {
    int x0 = 0, x1 = 0;  // pixels x0 .. x1 - 1
    int y = 0;
    int colour_class = 0;
};

// Appends the runs of rows [row_begin, row_end) of an 8-bit BGR image, row by row, each row's
// runs left to right; `row_first_run[y - row_begin]` is the index of row y's first run and the
// last element the total (so it has row_end - row_begin + 1 entries). Reuses the vectors' storage.
void extract_class_runs(const cv::Mat& bgr, const MarkerClassLut& lut, int row_begin, int row_end,
                        std::vector<ClassRun>& runs, std::vector<int>& row_first_run);

// The same for the whole image, scanning only the flagged tiles of `where`: the caller knows
// that every pixel of the others fails the class table's chroma bound (so none is in a run).
void extract_class_runs(const cv::Mat& bgr, const MarkerClassLut& lut, const ImageTiles& where, std::vector<ClassRun>& runs,
                        std::vector<int>& row_first_run);

// The class of every pixel (MarkerClassLut::kNoClass elsewhere) as an 8-bit image, for debug
// output and tests; `codes` true gives the paper's wavelength codes instead.
void classify_pixels(const cv::Mat& bgr, const MarkerClassLut& lut, cv::Mat& classes, bool codes = false);

}  // namespace huecap
