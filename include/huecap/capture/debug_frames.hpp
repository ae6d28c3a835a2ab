#pragma once
// Pictures that show what the capture decided (`huecap capture --debug-frames DIR`): for a few
// frames, each view's class mask and detected centres (detect/debug_images.hpp) and the labelled
// markers drawn over the left view.
#include <filesystem>
#include <opencv2/core/mat.hpp>

#include "huecap/capture/stereo_capture.hpp"

namespace huecap {

// The left view with each marker the capture labelled in its last frame circled and named in
// its colour class's display colour.
cv::Mat draw_labels(const cv::Mat& left, const StereoCapture& capture);

// A per-frame callback for capture_take: writes DIR/frameNNNNN_{left,right}_{classes,centres}.png
// and DIR/frameNNNNN_labels.png for the first `count` frames and for as many more where a
// non-optional marker went missing. Creates DIR; throws Error when it or a file cannot be written.
class DebugFrameWriter {
public:
    DebugFrameWriter(std::filesystem::path dir, int count);
    void operator()(const CaptureFrameView& frame);
    int written() const { return first_written_ + trouble_written_; }

private:
    std::filesystem::path dir_;
    int count_ = 0, first_written_ = 0, trouble_written_ = 0;
};

}  // namespace huecap
