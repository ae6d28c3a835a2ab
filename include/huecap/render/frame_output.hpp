#pragma once
// Where rendered frames go: numbered PNG files and H.264 MP4 video (yuv420p, so browsers and
// players take it), both written under temporary names and moved into place when complete.
#include <cstdio>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

namespace huecap::render {

struct VideoOptions {
    double fps = 30.0;
    int crf = 18;                       // x264 constant rate factor: 0 lossless .. 51 worst
    std::string preset = "veryfast";    // x264 speed preset
};

// Encodes BGR frames to MP4 through the ffmpeg command-line tool (libx264, yuv420p). The file
// appears at `path` only after close() succeeds; a writer destroyed before that removes its
// temporary file.
class VideoFileWriter {
public:
    // Throws Error when the size is not even (yuv420p halves it) or ffmpeg cannot be started.
    VideoFileWriter(const std::filesystem::path& path, int width, int height, const VideoOptions& options = {});
    ~VideoFileWriter();
    VideoFileWriter(const VideoFileWriter&) = delete;
    VideoFileWriter& operator=(const VideoFileWriter&) = delete;

    // A width x height CV_8UC3 BGR image. Throws Error on a wrong size or when ffmpeg fails.
    void write(const cv::Mat& frame);
    // Finishes the stream; throws Error (with ffmpeg's message) when encoding failed.
    void close();
    int frames_written() const { return frames_; }

private:
    std::filesystem::path path_, temp_, log_;
    int width_, height_;
    int frames_ = 0;
    std::FILE* pipe_ = nullptr;
};

// "frame_000012.png": zero-padded to `digits`.
std::string numbered_name(const std::string& stem, long number, int digits, const std::string& extension);
// Encodes and writes atomically; the format follows the extension (.png, .jpg). Throws Error.
void write_image(const cv::Mat& image, const std::filesystem::path& path);

// Stacks images into a grid (columns x rows), scaling each to `cell_width` wide.
cv::Mat contact_sheet(const std::vector<cv::Mat>& images, int columns, int cell_width);

}  // namespace huecap::render
