#include "huecap/capture/debug_frames.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "huecap/detect/debug_images.hpp"
#include "huecap/error.hpp"
#include "huecap/image_files.hpp"

namespace huecap {

namespace fs = std::filesystem;

cv::Mat draw_labels(const cv::Mat& left, const StereoCapture& capture) {
    cv::Mat out = left.clone();
    const TrackedFrame& frame = capture.last_frame();
    const auto& classes = capture.detector().classes();
    const TrackerModel& model = capture.model();
    for (std::size_t m = 0; m < frame.positions.size(); ++m) {
        if (!frame.positions[m].allFinite()) continue;
        const StereoProjection p = project(capture.rig(), frame.positions[m].cast<double>());
        if (!p.in_left_image) continue;
        const auto& rgb = classes[static_cast<std::size_t>(model.markers[m].colour_class)].display_srgb;
        const cv::Scalar colour(rgb[2], rgb[1], rgb[0]);
        const cv::Point at(static_cast<int>(std::lround(p.left.x())), static_cast<int>(std::lround(p.left.y())));
        const std::string& name = model.markers[m].name;
        cv::circle(out, at, 6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        cv::putText(out, name, at + cv::Point(8, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(out, name, at + cv::Point(8, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
    }
    return out;
}

DebugFrameWriter::DebugFrameWriter(fs::path dir, int count) : dir_(std::move(dir)), count_(count) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw Error("cannot create " + dir_.string() + ": " + ec.message());
}

void DebugFrameWriter::operator()(const CaptureFrameView& frame) {
    const bool first = first_written_ < count_;
    if (!first && (frame.capture.last_frame_complete() || trouble_written_ >= count_)) return;
    char stem[32];
    std::snprintf(stem, sizeof stem, "frame%05d", frame.index + 1);
    const MarkerDetector& detector = frame.capture.detector();
    write_detection_debug_images(dir_, std::string(stem) + "_left", frame.left(), frame.capture.left_blobs(), detector);
    write_detection_debug_images(dir_, std::string(stem) + "_right", frame.right(), frame.capture.right_blobs(), detector);
    const fs::path file = dir_ / (std::string(stem) + "_labels.png");
    write_image(file, draw_labels(frame.left(), frame.capture));
    ++(first ? first_written_ : trouble_written_);
}

}  // namespace huecap
