#pragma once
// One view of a take read and detected on a thread of its own, a few frames ahead of the
// caller: the source decodes on its thread, each view's detector runs on this one, and the
// caller links and tracks, all at once; a frame changes hands with one queue operation, so a
// thread that the machine's load delays holds up the others only once its queue runs dry. At
// most `depth` frames wait; their images and blob lists are reused, so memory does not grow
// with the take. An error of the source or the detector is thrown by the next() that reaches it.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "huecap/detect/marker_detector.hpp"
#include "huecap/stereo/frame_source.hpp"

namespace huecap {

struct DetectedFrame {
    cv::Mat image;
    std::vector<Blob> blobs;
    std::string name;  // the source's last_frame_name() for it
};

class DetectingReader {
public:
    // Reads at most `max_frames` frames (0: all) of `source`, detecting each with a detector of
    // its own made from `detector` (its class table and options).
    DetectingReader(FrameSource& source, const MarkerDetector& detector, int max_frames = 0, int depth = 3);
    ~DetectingReader();
    DetectingReader(const DetectingReader&) = delete;
    DetectingReader& operator=(const DetectingReader&) = delete;

    // The next frame into `frame` (whose previous contents go back for reuse); false at the end.
    bool next(DetectedFrame& frame);

private:
    void run();

    FrameSource& source_;
    MarkerDetector detector_;
    const int max_frames_, depth_;

    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<DetectedFrame> ready_;
    std::vector<DetectedFrame> free_;
    bool ended_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;
};

}  // namespace huecap
