#include "prefetched_frames.hpp"

#include <algorithm>

namespace huecap {

PrefetchedFrames::PrefetchedFrames(std::unique_ptr<FrameSource> inner, int depth, int limit)
    : inner_(std::move(inner)), depth_(std::max(1, depth)), limit_(std::max(0, limit)),
      frame_count_(limit_ > 0 && inner_->frame_count() >= 0 ? std::min(limit_, inner_->frame_count()) : inner_->frame_count()),
      fps_(inner_->fps()) {
    reader_ = std::thread([this] { run(); });
}

PrefetchedFrames::~PrefetchedFrames() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    reader_.join();  // it finishes the frame it is reading, then sees stop_
}

void PrefetchedFrames::run() {
    for (int read = 0;; ++read) {
        Frame frame;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] { return stop_ || static_cast<int>(ready_.size()) < depth_; });
            if (stop_) return;
            if (!free_.empty()) {
                frame.image = std::move(free_.back());
                free_.pop_back();
            }
        }
        bool got = false;
        std::exception_ptr error;
        try {
            got = (limit_ == 0 || read < limit_) && inner_->read(frame.image);
            if (got) frame.name = inner_->last_frame_name();
        } catch (...) {
            error = std::current_exception();
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (got) {
                ready_.push_back(std::move(frame));
            } else {
                ended_ = true;
                error_ = error;
            }
        }
        changed_.notify_all();
        if (!got) return;
    }
}

bool PrefetchedFrames::read(cv::Mat& bgr) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || ended_; });
    if (ready_.empty()) {
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
        return false;
    }
    Frame frame = std::move(ready_.front());
    ready_.pop_front();
    // The caller's previous image goes back to the reader unless someone else still holds it.
    if (!bgr.empty() && bgr.u && bgr.u->refcount == 1 && static_cast<int>(free_.size()) < depth_) free_.push_back(bgr);
    bgr = std::move(frame.image);
    last_name_ = std::move(frame.name);
    lock.unlock();
    changed_.notify_all();
    return true;
}

}  // namespace huecap
