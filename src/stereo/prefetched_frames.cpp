#include "prefetched_frames.hpp"

#include <algorithm>
#include <utility>

namespace huecap {

PrefetchedFrames::PrefetchedFrames(std::unique_ptr<FrameSource> inner, int depth, int limit)
    : inner_(std::move(inner)), limit_(std::max(0, limit)),
      frame_count_(limit_ > 0 && inner_->frame_count() >= 0 ? std::min(limit_, inner_->frame_count()) : inner_->frame_count()),
      fps_(inner_->fps()),
      // An image goes back to the reader unless someone else still holds it.
      ahead_([this](Frame& frame) { return produce(frame); }, depth,
             [](const Frame& frame) { return image_held_alone(frame.image); }) {}

bool PrefetchedFrames::produce(Frame& frame) {
    if (limit_ > 0 && produced_ >= limit_) return false;
    if (!inner_->read(frame.image)) return false;
    ++produced_;
    frame.name = inner_->last_frame_name();
    return true;
}

bool PrefetchedFrames::read(cv::Mat& bgr) {
    Frame frame{std::move(bgr), {}};  // the caller's previous image, to be decoded into again
    if (!ahead_.next(frame)) {
        bgr = std::move(frame.image);
        return false;
    }
    bgr = std::move(frame.image);
    last_name_ = std::move(frame.name);
    return true;
}

}  // namespace huecap
