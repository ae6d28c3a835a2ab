#include "huecap/capture/stereo_capture.hpp"

#include <algorithm>

#include "background_job.hpp"
#include "detecting_reader.hpp"
#include "huecap/capture/marker_set_tracker_model.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace {

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// Both views must have the rig's image size; `left_name`, `right_name` say which frames they
// were, when known.
void check_frame_sizes(const StereoRig& rig, const cv::Size& left, const cv::Size& right, int frame,
                       const std::string& left_name = {}, const std::string& right_name = {}) {
    if (left.width == rig.width() && left.height == rig.height() && right == left) return;
    const auto named = [](const std::string& n) { return n.empty() ? std::string() : " " + n; };
    throw Error("frame " + std::to_string(frame + 1) + ": left" + named(left_name) + " is " + size_text(left) +
                ", right" + named(right_name) + " is " + size_text(right) + ", but the rig is " +
                std::to_string(rig.width()) + "x" + std::to_string(rig.height()));
}

}  // namespace

StereoCapture::StereoCapture(StereoRig rig, const MarkerSet& set, const MarkerColourSet& colours,
                             StereoCaptureOptions options)
    : StereoCapture(std::move(rig), tracker_model_from_marker_set(set, colours),
                    MarkerDetector(colours, options.detector).shared_lut(), options, optional_marker_names(set)) {}

StereoCapture::StereoCapture(StereoRig rig, TrackerModel model, std::shared_ptr<const MarkerClassLut> lut,
                             StereoCaptureOptions options, std::vector<std::string> optional_markers)
    : rig_(rig), session_(std::move(rig), std::move(model), options.session),
      optional_markers_(std::move(optional_markers)) {
    if (lut) {
        detector_ = std::make_unique<MarkerDetector>(lut, options.detector);
        right_detector_ = std::make_unique<MarkerDetector>(std::move(lut), options.detector);
    }
    for (const std::string& name : session_.sequence().names)
        is_optional_.push_back(std::find(optional_markers_.begin(), optional_markers_.end(), name) != optional_markers_.end());
}

StereoCapture::~StereoCapture() = default;
StereoCapture::StereoCapture(StereoCapture&&) noexcept = default;

const TrackerModel& StereoCapture::model() const { return session_.model(); }

const MarkerDetector& StereoCapture::detector() const {
    if (!detector_) throw Error("capture: no class table was given, so frames cannot be detected (only blobs added)");
    return *detector_;
}

const TrackedFrame& StereoCapture::add_frame(const cv::Mat& left, const cv::Mat& right) {
    if (!detector_) detector();  // throws
    check_frame_sizes(rig_, left.size(), right.size(), frames());
    if (!right_job_) right_job_ = std::make_unique<BackgroundJob>();
    right_job_->start([&] { right_detector_->detect(right, right_blobs_); });
    try {
        detector_->detect(left, left_blobs_);
    } catch (...) {
        right_job_->wait();  // it uses right_blobs_: let it finish before anything else does
        throw;
    }
    right_job_->wait();
    return session_.add_frame(left_blobs_, right_blobs_);
}

const TrackedFrame& StereoCapture::add_blobs(const std::vector<Blob>& left, const std::vector<Blob>& right) {
    if (&left != &left_blobs_) left_blobs_ = left;
    if (&right != &right_blobs_) right_blobs_ = right;
    return session_.add_frame(left_blobs_, right_blobs_);
}

int StereoCapture::last_frame_found() const {
    const auto& p = last_frame().point_of_marker;
    return static_cast<int>(std::count_if(p.begin(), p.end(), [](int i) { return i >= 0; }));
}

bool StereoCapture::last_frame_complete() const {
    const auto& p = last_frame().point_of_marker;
    for (std::size_t m = 0; m < p.size(); ++m)
        if (p[m] < 0 && !is_optional_[m]) return false;
    return true;
}

CaptureResult StereoCapture::result() const {
    CaptureResult out;
    out.markers = session_.result(optional_markers_);
    out.stats = session_.stats();
    const std::vector<std::string>& all = session_.sequence().names;
    for (const std::string& name : out.markers.names) {
        const auto m = static_cast<std::size_t>(std::find(all.begin(), all.end(), name) - all.begin());
        if (m == all.size()) continue;  // an unlabelled trajectory (*1, *2, ...)
        MarkerCaptureReport r;
        r.name = name;
        r.missing = out.stats.missing[m];
        r.found = out.stats.frames - r.missing;
        r.gaps = out.stats.gaps[m];
        r.longest_gap = out.stats.longest_gap[m];
        r.swaps_repaired = out.stats.repaired[m];
        out.report.push_back(r);
    }
    return out;
}

const cv::Mat& CaptureFrameView::left() const { return left_.whole_bgr(scratch_); }
const cv::Mat& CaptureFrameView::right() const { return right_.whole_bgr(scratch_); }

CaptureResult capture_take(FrameSource& left, FrameSource& right, StereoCapture& capture,
                           const CaptureFrameCallback& on_frame) {
    // Each view is read and detected ahead on a thread of its own; this thread links and tracks.
    DetectingReader left_frames(left, capture.detector()), right_frames(right, capture.detector());
    DetectedFrame l, r;
    Yuv420Scratch scratch;  // converts a frame in full when on_frame asks for its image
    bool left_ended = false, right_ended = false;
    int index = 0;
    for (;;) {
        left_ended = !left_frames.next(l);
        right_ended = !right_frames.next(r);
        if (left_ended || right_ended) break;
        check_frame_sizes(capture.rig(), l.frame.size(), r.frame.size(), index, l.frame.name, r.frame.name);
        capture.add_blobs(l.blobs, r.blobs);
        if (on_frame) on_frame(CaptureFrameView(index, l.frame, r.frame, capture, scratch));
        ++index;
    }
    if (index == 0) throw Error("no frame could be read from both views");
    if (capture.stats().labelled == 0)
        throw Error("no marker was captured in " + std::to_string(index) +
                    " frames: check that the rig file belongs to these views and that the marker colours (--colours) "
                    "and the marker set match the suit");
    CaptureResult out = capture.result();
    if (left_ended != right_ended) out.longer_view = left_ended ? "right" : "left";
    return out;
}

int expected_frame_count(const FrameSource& left, const FrameSource& right, int max_frames) {
    int total = std::min(left.frame_count(), right.frame_count());
    if (left.frame_count() < 0 || right.frame_count() < 0) total = std::max(left.frame_count(), right.frame_count());
    if (max_frames > 0) total = total > 0 ? std::min(total, max_frames) : max_frames;
    return total;
}

double take_frame_rate(double requested, const FrameSource& left) {
    if (requested > 0) return requested;
    return left.fps() > 0 ? left.fps() : 0.0;
}

}  // namespace huecap
