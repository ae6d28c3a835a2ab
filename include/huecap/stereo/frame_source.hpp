#pragma once
// Where camera frames come from: a video file (decoded in-process by ffmpeg's libraries with
// full-resolution colour, ffmpeg_decoder.hpp), a folder of images or a glob
// of images. Frames are decoded a few ahead on a thread of their own (overlapping with the
// caller's work on the current one); memory does not grow with the take.
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "huecap/stereo/camera_frame.hpp"

namespace huecap {

// The images a folder or a glob names, in natural order (left2 before left10). Throws Error
// naming the pattern when it matches no image.
std::vector<std::filesystem::path> list_images(const std::string& folder_or_glob);

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // Next frame as 8-bit BGR (grey images are expanded); false at the end. Throws Error on a
    // file that cannot be decoded.
    virtual bool read(cv::Mat& bgr) = 0;
    // The next frame as the capture chain takes it (camera_frame.hpp): video as its planes, to
    // be converted where needed; other sources BGR, through read(). Sets the frame's name.
    virtual bool read_frame(CameraFrame& frame);
    // Number of frames, or -1 when the container does not say.
    virtual int frame_count() const = 0;
    // Frames per second, or 0 when unknown (image sequences).
    virtual double fps() const = 0;
    // What the last frame read was, for messages ("left012.png", "take.mp4 frame 12").
    virtual std::string last_frame_name() const = 0;
};

// A folder, a glob (containing * ? or [) or a video file. Throws Error when it cannot be opened.
// With `max_frames` > 0 it ends after that many frames, and decodes none beyond them.
std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, int max_frames = 0);

// Whether a reader may decode into `image` again: it is empty, or no other cv::Mat holds its pixels.
bool image_reusable(const cv::Mat& image);

}  // namespace huecap
