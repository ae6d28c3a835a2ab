#pragma once
// Video decoding in-process with ffmpeg's libraries (libavformat, libavcodec), with the colour
// planes interpolated to full resolution. Camera video stores colour at half resolution (4:2:0);
// OpenCV's decoder repeats each colour sample over 2 x 2 pixels, which turns a marker's round
// edge into steps and moves its centre by tenths of a pixel, a different amount in each view.
// Interpolated colour keeps the edge smooth (demo take: 3-D marker RMS 27 -> 20 mm). The
// decoder's own 4:2:0 planes are handed on as they are (camera_frame.hpp; converted to BGR where
// needed, yuv420_to_bgr.hpp), without a copy or a pipe in between; other pixel formats are first
// brought to video-range yuv420p by libswscale, and frames of odd width or height to BGR
// (bicubic, full chroma). One process
// opens, probes and decodes: no ffmpeg program is started, and nothing of ffmpeg's reaches the
// terminal (its messages go into the Error a failure throws).
#include <cstdint>
#include <filesystem>
#include <string>

#include "huecap/stereo/camera_frame.hpp"

struct AVFormatContext;
struct AVCodecContext;
struct AVPacket;
struct AVFrame;
struct SwsContext;

namespace huecap {

class FfmpegDecoder {
public:
    // Opens `file` and reads its header. `threads`: decoder threads (1 decodes on the caller's
    // thread; 0 lets ffmpeg choose). Throws Error naming the file when it holds no video ffmpeg
    // decodes.
    explicit FfmpegDecoder(const std::filesystem::path& file, int threads = 1);
    ~FfmpegDecoder();
    FfmpegDecoder(const FfmpegDecoder&) = delete;
    FfmpegDecoder& operator=(const FfmpegDecoder&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    // From the container: frames (-1 when it does not say) and frames per second (0 unknown).
    int frame_count() const { return frame_count_; }
    double fps() const { return fps_; }

    // The next frame as 4:2:0 planes (the decoder's own, or brought to yuv420p), to be converted
    // where needed; frames of odd size come as BGR. False at the end of the video. Throws Error
    // naming the file when the video cannot be decoded.
    bool read(CameraFrame& frame);

private:
    bool next_frame();  // the next decoded frame into frame_; false at the end
    void release();     // frees whatever is open
    [[noreturn]] void fail(const std::string& what, int code) const;

    std::filesystem::path file_;
    int width_ = 0, height_ = 0, frame_count_ = -1;
    double fps_ = 0.0;
    int stream_ = -1;
    bool flushed_ = false, ended_ = false;
    AVFormatContext* format_ = nullptr;
    AVCodecContext* codec_ = nullptr;
    AVPacket* packet_ = nullptr;
    AVFrame* frame_ = nullptr;
    SwsContext* convert_ = nullptr;     // for frames not in yuv420p (or of odd size)
    int convert_from_ = -1;             // the pixel format convert_ was made for
};

}  // namespace huecap
