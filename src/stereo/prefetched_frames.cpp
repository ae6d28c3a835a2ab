#include "prefetched_frames.hpp"

#include <algorithm>
#include <utility>

namespace huecap {

PrefetchedFrames::PrefetchedFrames(std::unique_ptr<FrameSource> inner, int depth, int limit)
    : inner_(std::move(inner)), limit_(std::max(0, limit)),
      frame_count_(limit_ > 0 && inner_->frame_count() >= 0 ? std::min(limit_, inner_->frame_count()) : inner_->frame_count()),
      fps_(inner_->fps()),
      // A frame goes back to the reader unless someone else still holds its image.
      ahead_([this](CameraFrame& frame) { return produce(frame); }, depth,
             [](const CameraFrame& frame) { return image_reusable(frame.bgr); }) {}

bool PrefetchedFrames::produce(CameraFrame& frame) {
    if (limit_ > 0 && produced_ >= limit_) return false;
    if (!inner_->read_frame(frame)) return false;
    ++produced_;
    return true;
}

bool PrefetchedFrames::read_frame(CameraFrame& frame) {
    if (!ahead_.next(frame)) return false;
    last_name_ = frame.name;
    return true;
}

bool PrefetchedFrames::read(cv::Mat& bgr) {
    // The caller's previous image is held_'s: let go of it, so held_ can be decoded into again.
    if (bgr.data && bgr.data == held_.bgr.data) bgr.release();
    if (!read_frame(held_)) {
        bgr = held_.bgr;
        return false;
    }
    bgr = held_.whole_bgr(scratch_);
    return true;
}

}  // namespace huecap
