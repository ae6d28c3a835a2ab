#include "huecap/stereo/camera_frame.hpp"

#include "huecap/error.hpp"

namespace huecap {

Yuv420Planes CameraFrame::planes() const {
    if (held) return borrowed;
    const std::size_t luma = static_cast<std::size_t>(width) * height;
    return {yuv.data(), yuv.data() + luma, yuv.data() + luma + luma / 4, width, width / 2, width, height};
}

void CameraFrame::make_planar(int frame_width, int frame_height) {
    held.reset();
    borrowed = {};
    planar = true;
    width = frame_width;
    height = frame_height;
    yuv.resize(static_cast<std::size_t>(width) * height * 3 / 2);
    converted.reset(width, height, 0, kConvertTile);
}

void CameraFrame::borrow_planes(const Yuv420Planes& planes, std::shared_ptr<const void> owner) {
    held = std::move(owner);
    borrowed = planes;
    planar = true;
    width = planes.width;
    height = planes.height;
    converted.reset(width, height, 0, kConvertTile);
}

void CameraFrame::convert(const ImageTiles& tiles, Yuv420Scratch& scratch) {
    if (!planar) return;
    if (tiles.size != kConvertTile || !tiles.fits(width, height))
        throw Error("frame " + name + ": tiles of another frame or tile size");
    ImageTiles& left = scratch.tiles;  // flagged and not converted yet
    left.reset(width, height, 0, kConvertTile);
    bool any = false;
    for (std::size_t t = 0; t < left.flags.size(); ++t) {
        left.flags[t] = tiles.flags[t] && !converted.flags[t];
        any |= left.flags[t] != 0;
        converted.flags[t] |= left.flags[t];
    }
    if (any) yuv420_to_bgr_tiles(planes(), left, bgr, scratch);
    else bgr.create(height, width, CV_8UC3);
}

const cv::Mat& CameraFrame::whole_bgr(Yuv420Scratch& scratch) {
    if (planar) {
        scratch.all_tiles.reset(width, height, 1, kConvertTile);
        convert(scratch.all_tiles, scratch);
    }
    return bgr;
}

}  // namespace huecap
