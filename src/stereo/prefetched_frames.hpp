#pragma once
// Reads a frame source ahead on a thread of its own (read_ahead.hpp), so decoding the next
// frames overlaps with whatever the caller does with this one (detecting markers). At most
// `depth` frames wait; the frames the caller hands back are decoded into again, so memory does
// not grow with the take and a frame costs no allocation. An error in the reader is thrown by
// the read that reaches it. Video frames travel as their planes (camera_frame.hpp): read_frame()
// hands them on so, read() converts them to BGR on the caller's thread.
#include <memory>
#include <string>

#include "huecap/read_ahead.hpp"
#include "huecap/stereo/frame_source.hpp"

namespace huecap {

class PrefetchedFrames : public FrameSource {
public:
    // `inner`'s frame_count() and fps() must not depend on its reads (they are asked from the
    // caller's thread while the reader thread reads). With `limit` > 0 it ends after that many
    // frames, reading none beyond them.
    explicit PrefetchedFrames(std::unique_ptr<FrameSource> inner, int depth = 3, int limit = 0);

    bool read(cv::Mat& bgr) override;
    bool read_frame(CameraFrame& frame) override;
    int frame_count() const override { return frame_count_; }
    double fps() const override { return fps_; }
    std::string last_frame_name() const override { return last_name_; }

private:
    bool produce(CameraFrame& frame);  // on the reader thread

    std::unique_ptr<FrameSource> inner_;
    const int limit_;
    const int frame_count_;
    const double fps_;
    int produced_ = 0;  // frames read from inner_ (reader thread only)
    std::string last_name_;
    CameraFrame held_;  // read(): the frame whose image the caller has
    Yuv420Scratch scratch_;
    ReadAhead<CameraFrame> ahead_;  // last: its thread uses the members above
};

}  // namespace huecap
