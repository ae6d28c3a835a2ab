#pragma once
// Camera video's 4:2:0 frames (a full-resolution luma plane, colour planes at half resolution
// both ways) to 8-bit BGR with the colour planes interpolated to full resolution. Repeating each
// colour sample over 2 x 2 pixels turns a marker's round edge into steps and moves its centre by
// tenths of a pixel; bilinear interpolation keeps the edge smooth. Colour samples are taken to
// sit halfway between two columns and two rows, where ffmpeg's encoder and its full-chroma
// conversion put them (marker centres then stay where ffmpeg's own decoding put them). The
// matrix is BT.601 with video range (Y 16..235, U and V 16..240), ffmpeg's default. One pass
// over the frame, SSE2 for 16 pixels at a time (and SSSE3 to interleave them where the processor
// has it).
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <utility>
#include <vector>

#include "huecap/image_tiles.hpp"

namespace huecap {

struct Yuv420Planes {
    const std::uint8_t* y = nullptr;
    const std::uint8_t* u = nullptr;
    const std::uint8_t* v = nullptr;
    int y_stride = 0, uv_stride = 0;  // bytes per row
    int width = 0, height = 0;        // of the luma plane; even
};

// Scratch rows the conversion reuses, so a call allocates nothing once grown.
struct Yuv420Scratch {
    std::vector<std::int16_t> u_row, v_row;
    std::vector<std::uint8_t> planar;  // one row's blue, green and red before interleaving
    std::vector<std::uint8_t> darkest, farthest;  // yuv420_colour_tiles: per column of a tile row
    ImageTiles tiles, all_tiles;                  // CameraFrame: tiles still to convert, every tile
    std::vector<std::pair<int, int>> spans;       // yuv420_to_bgr_tiles: one row of tiles' stretches
};

// Throws Error unless the frame has a positive, even width and height (4:2:0 halves both).
void check_planes(const Yuv420Planes& in);

// Writes a width x height CV_8UC3 BGR image (reallocated only when its size or type differs).
void yuv420_to_bgr(const Yuv420Planes& in, cv::Mat& bgr, Yuv420Scratch& scratch);

// The same, but only the pixels of the flagged tiles (which must be of this frame's size, an
// even number of pixels a side) and at most 8 pixels beside a stretch of them (the vector path
// converts 16 at a time); the others keep what `bgr` held. A pixel converted here equals the
// one yuv420_to_bgr gives.
void yuv420_to_bgr_tiles(const Yuv420Planes& in, const ImageTiles& tiles, cv::Mat& bgr, Yuv420Scratch& scratch);

}  // namespace huecap
