#include "detecting_reader.hpp"

#include <algorithm>
#include <utility>

namespace huecap {

DetectingReader::DetectingReader(FrameSource& source, const MarkerDetector& detector, int max_frames, int depth)
    : source_(source), detector_(detector), max_frames_(max_frames), depth_(std::max(1, depth)) {
    thread_ = std::thread([this] { run(); });
}

DetectingReader::~DetectingReader() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();  // it finishes the frame it is on, then sees stop_
}

void DetectingReader::run() {
    for (int read = 0;; ++read) {
        DetectedFrame frame;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] { return stop_ || static_cast<int>(ready_.size()) < depth_; });
            if (stop_) return;
            if (!free_.empty()) {
                frame = std::move(free_.back());
                free_.pop_back();
            }
        }
        bool got = false;
        std::exception_ptr error;
        try {
            got = (max_frames_ <= 0 || read < max_frames_) && source_.read(frame.image);
            if (got) {
                frame.name = source_.last_frame_name();
                detector_.detect(frame.image, frame.blobs);
            }
        } catch (...) {
            got = false;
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

bool DetectingReader::next(DetectedFrame& frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || ended_; });
    if (ready_.empty()) {
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
        return false;
    }
    // The caller's previous frame goes back unless someone else still holds its image.
    if (!frame.image.empty() && frame.image.u && frame.image.u->refcount == 1 && static_cast<int>(free_.size()) < depth_)
        free_.push_back(std::move(frame));
    frame = std::move(ready_.front());
    ready_.pop_front();
    lock.unlock();
    changed_.notify_all();
    return true;
}

}  // namespace huecap
