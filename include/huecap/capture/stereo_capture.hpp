#pragma once
// The capture chain of a colour-marker take, in one place: both views of a frame detected,
// linked, triangulated and tracked into labelled markers, with the take's figures counted once
// (CaptureStats) and a per-marker report. `huecap capture`, `huecap demo`, the tests and the
// benchmarks all run it; frames come from two FrameSources (capture_take) or are handed over in
// memory (add_frame), or, for callers with their own detector, as blobs (add_blobs).
#include <functional>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "huecap/detect/marker_detector.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/stereo/frame_source.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/track/capture_session.hpp"

namespace huecap {

class BackgroundJob;

struct StereoCaptureOptions {
    DetectorOptions detector;
    CaptureOptions session;  // link, size tests, tracker; session.tracker.rate is the take's rate
};

// One marker of a captured take, as the capture summary shows it.
struct MarkerCaptureReport {
    std::string name;
    int found = 0;        // frames with a sample
    int missing = 0;      // frames without one
    int gaps = 0;         // runs of missing frames
    int longest_gap = 0;  // frames in the longest run
    int swaps_repaired = 0;  // frames whose label the body check changed (a swap or a wrong point put right)
    double found_fraction() const { return found + missing > 0 ? double(found) / (found + missing) : 0.0; }
};

struct CaptureResult {
    // Optional markers never seen are left out; the points no marker took follow as unlabelled
    // trajectories *1, *2, ... (stats.unlabelled points in all).
    MarkerSequence markers;
    CaptureStats stats;      // per-marker vectors in the tracker model's order (all markers)
    std::vector<MarkerCaptureReport> report;  // one per labelled marker of `markers`, in its order
    // capture_take only: "left" or "right" when that view had more frames (the extra ones are
    // ignored), else empty.
    std::string longer_view;
};

class StereoCapture {
public:
    // From a marker set (tracker model, optional markers) and its colours, for which the
    // detector's class table is built. Throws Error as tracker_model_from_marker_set does.
    StereoCapture(StereoRig rig, const MarkerSet& set, const MarkerColourSet& colours,
                  StereoCaptureOptions options = {});
    // From a tracker model and a class table, shared with other detectors; `lut` may be null for
    // a capture fed blobs only (add_frame then throws). Markers in `optional_markers` are left
    // out of the result when never seen.
    StereoCapture(StereoRig rig, TrackerModel model, std::shared_ptr<const MarkerClassLut> lut,
                  StereoCaptureOptions options = {}, std::vector<std::string> optional_markers = {});
    ~StereoCapture();
    StereoCapture(StereoCapture&&) noexcept;

    // Detects both views (8-bit BGR, the rig's image size; Error otherwise), the right one on a
    // thread of the capture's own while the caller's thread does the left, then add_blobs.
    const TrackedFrame& add_frame(const cv::Mat& left, const cv::Mat& right);
    // Links, triangulates and labels one frame's blobs.
    const TrackedFrame& add_blobs(const std::vector<Blob>& left, const std::vector<Blob>& right);

    int frames() const { return session_.stats().frames; }
    const StereoRig& rig() const { return rig_; }
    const TrackerModel& model() const;
    const MarkerDetector& detector() const;  // throws Error without a class table
    bool has_detector() const { return detector_ != nullptr; }
    // The last frame: its blobs (add_frame), links and labels.
    const std::vector<Blob>& left_blobs() const { return left_blobs_; }
    const std::vector<Blob>& right_blobs() const { return right_blobs_; }
    const std::vector<StereoLink>& last_links() const { return session_.last_links(); }
    const std::vector<LinkFate>& last_fates() const { return session_.last_fates(); }
    const TrackedFrame& last_frame() const { return session_.last_frame(); }
    // Markers labelled in the last frame, and whether every non-optional one was.
    int last_frame_found() const;
    bool last_frame_complete() const;
    // The take so far (every model marker) and its figures.
    const MarkerSequence& sequence() const { return session_.sequence(); }
    const CaptureStats& stats() const { return session_.stats(); }

    CaptureResult result() const;

private:
    StereoRig rig_;
    std::unique_ptr<MarkerDetector> detector_;
    std::unique_ptr<MarkerDetector> right_detector_;  // its own buffers, the same class table
    std::unique_ptr<BackgroundJob> right_job_;
    CaptureSession session_;
    std::vector<std::string> optional_markers_;
    std::vector<char> is_optional_;  // per model marker
    std::vector<Blob> left_blobs_, right_blobs_;
};

// What a per-frame callback sees: the frame's number (0-based), both images and the capture
// with that frame added. A video frame is converted to BGR in full only when its image is asked
// for (detection converts just the parts near marker colour).
class CaptureFrameView {
public:
    CaptureFrameView(int index, CameraFrame& left, CameraFrame& right, const StereoCapture& capture, Yuv420Scratch& scratch)
        : index(index), capture(capture), left_(left), right_(right), scratch_(scratch) {}
    const cv::Mat& left() const;
    const cv::Mat& right() const;

    const int index;
    const StereoCapture& capture;

private:
    CameraFrame& left_;
    CameraFrame& right_;
    Yuv420Scratch& scratch_;
};
using CaptureFrameCallback = std::function<void(const CaptureFrameView&)>;

// Reads both sources frame by frame to the end of the shorter (a source limits its own frames:
// open_frame_source) into `capture`, calling `on_frame` after each. Each view is read and detected a few frames ahead on a thread of its
// own (with a copy of the capture's detector), while the caller's thread links and tracks. Throws Error when a frame's size differs from the other view's or the
// rig's (naming both), when no frame could be read, or when no marker was captured in any frame.
CaptureResult capture_take(FrameSource& left, FrameSource& right, StereoCapture& capture,
                           const CaptureFrameCallback& on_frame = {});

// Frames capture_take will read from the two sources (for a progress bar), or -1 when neither
// says.
int expected_frame_count(const FrameSource& left, const FrameSource& right, int max_frames = 0);

// The take's frame rate: `requested` when positive, else the left source's, else 0 (unknown).
double take_frame_rate(double requested, const FrameSource& left);

}  // namespace huecap
