#pragma once
// One frame of a view as the capture chain hands it on. From video it is the decoder's 4:2:0
// planes, converted to BGR only in the tiles that are asked for (the marker detector reads BGR
// only near marker colour: yuv420_colour_tiles.hpp); from images it is BGR throughout. Its
// buffers are reused from frame to frame.
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "huecap/image_tiles.hpp"
#include "huecap/stereo/yuv420_to_bgr.hpp"

namespace huecap {

struct CameraFrame {
    static constexpr int kConvertTile = 8;  // BGR is converted in tiles of this size
    cv::Mat bgr;         // BGR throughout, or, when planar, in the tiles `converted` flags
    bool planar = false;
    int width = 0, height = 0;       // planar: the frame's size (even)
    std::vector<std::uint8_t> yuv;   // planar, made here: Y (width x height), then U and V (width/2 x height/2)
    // Planar, from the decoder: its planes as they are, kept alive by `held` (else empty).
    Yuv420Planes borrowed;
    std::shared_ptr<const void> held;
    ImageTiles converted;            // planar: the tiles of `bgr` converted so far
    std::string name;                // what the frame was, for messages

    cv::Size size() const { return planar ? cv::Size(width, height) : bgr.size(); }
    Yuv420Planes planes() const;
    // Planar, width x height (even), nothing converted yet, its planes to be filled into `yuv`.
    void make_planar(int frame_width, int frame_height);
    // Planar, nothing converted yet, its planes `planes` (even size) as long as `owner` lives.
    void borrow_planes(const Yuv420Planes& planes, std::shared_ptr<const void> owner);
    // BGR in the flagged tiles (of kConvertTile) as well (of a planar frame; BGR frames are
    // whole already).
    void convert(const ImageTiles& tiles, Yuv420Scratch& scratch);
    // BGR everywhere.
    const cv::Mat& whole_bgr(Yuv420Scratch& scratch);
};

}  // namespace huecap
