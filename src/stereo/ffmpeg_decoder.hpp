#pragma once
// Video decoding through the ffmpeg command-line tool, with the colour planes interpolated to
// full resolution. Camera video stores colour at half resolution (4:2:0); OpenCV's decoder
// repeats each colour sample over 2 x 2 pixels, which turns a marker's round edge into steps and
// moves its centre by tenths of a pixel, a different amount in each view. Interpolated colour
// keeps the edge smooth (demo take: 3-D marker RMS 27 -> 20 mm). ffmpeg hands over the 4:2:0
// planes as decoded and huecap interpolates and converts them (yuv420_to_bgr.hpp): ffmpeg's own
// full-chroma conversion to BGR cost three times the decoding. Frames of odd width or height
// still come from ffmpeg as BGR.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <sys/types.h>
#include <vector>

#include "huecap/stereo/yuv420_to_bgr.hpp"

namespace huecap {

class FfmpegDecoder {
public:
    // Whether `ffmpeg` can be run (looked up once).
    static bool available();
    // Starts decoding `file` to width x height BGR frames. Throws Error when ffmpeg cannot start.
    FfmpegDecoder(const std::filesystem::path& file, int width, int height);
    ~FfmpegDecoder();
    FfmpegDecoder(const FfmpegDecoder&) = delete;
    FfmpegDecoder& operator=(const FfmpegDecoder&) = delete;

    // The next frame; false at the end of the video. Throws Error when ffmpeg stops mid-frame
    // or fails.
    bool read(cv::Mat& bgr);

private:
    int finish();  // waits for ffmpeg; its wait status (0 when it was not running)

    std::filesystem::path file_;
    int width_, height_;
    bool planar_;                      // 4:2:0 planes from ffmpeg (even sizes), else BGR
    std::vector<std::uint8_t> planes_;  // one 4:2:0 frame as read
    Yuv420Scratch scratch_;
    pid_t child_ = -1;
    std::FILE* pipe_ = nullptr;
};

}  // namespace huecap
