#pragma once
// Reads a frame source ahead on a thread of its own, so decoding the next frames overlaps with
// whatever the caller does with this one (detecting markers). At most `depth` frames wait;
// buffers the caller hands back are reused, so memory does not grow with the take and a frame
// costs no allocation. An error in the reader is thrown by the read() that reaches it.
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "huecap/stereo/frame_source.hpp"

namespace huecap {

class PrefetchedFrames : public FrameSource {
public:
    // `inner`'s frame_count() and fps() must not depend on its reads (they are asked from the
    // caller's thread while the reader thread reads). With `limit` > 0 it ends after that many
    // frames, reading none beyond them.
    explicit PrefetchedFrames(std::unique_ptr<FrameSource> inner, int depth = 3, int limit = 0);
    ~PrefetchedFrames() override;

    bool read(cv::Mat& bgr) override;
    int frame_count() const override { return frame_count_; }
    double fps() const override { return fps_; }
    std::string last_frame_name() const override { return last_name_; }

private:
    struct Frame {
        cv::Mat image;
        std::string name;
    };
    void run();

    std::unique_ptr<FrameSource> inner_;
    const int depth_;
    const int limit_;
    const int frame_count_;
    const double fps_;
    std::string last_name_;

    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Frame> ready_;
    std::vector<cv::Mat> free_;  // buffers the caller gave back
    bool ended_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread reader_;
};

}  // namespace huecap
