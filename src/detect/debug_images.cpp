#include "huecap/detect/debug_images.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "huecap/detect/class_runs.hpp"
#include "huecap/error.hpp"
#include "huecap/image_files.hpp"

namespace huecap {

cv::Mat draw_class_mask(const cv::Mat& bgr, const MarkerDetector& detector) {
    cv::Mat classes;
    classify_pixels(bgr, detector.lut(), classes);
    cv::Mat out(bgr.rows, bgr.cols, CV_8UC3, cv::Scalar(40, 40, 40));
    const auto& set = detector.classes();
    for (int y = 0; y < bgr.rows; ++y) {
        const std::uint8_t* c = classes.ptr<std::uint8_t>(y);
        cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < bgr.cols; ++x)
            if (c[x] < set.size()) {
                const auto& d = set[c[x]].display_srgb;
                o[x] = cv::Vec3b(d[2], d[1], d[0]);
            }
    }
    return out;
}

cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Blob>& blobs, const MarkerDetector& detector) {
    cv::Mat out = bgr.clone();
    const auto& set = detector.classes();
    constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
    for (const Blob& b : blobs) {
        const cv::Point c(static_cast<int>(std::lround(b.centre.x() * (1 << kShift))),
                          static_cast<int>(std::lround(b.centre.y() * (1 << kShift))));
        const int r = static_cast<int>(std::lround(std::sqrt(std::max(b.area, 1.0) / 3.14159265) * (1 << kShift)));
        const cv::Scalar ink = b.clipped ? cv::Scalar(160, 160, 160) : cv::Scalar(255, 255, 255);
        cv::circle(out, c, r + (2 << kShift), ink, 1, cv::LINE_AA, kShift);
        const int arm = 4 << kShift;
        cv::line(out, c - cv::Point(arm, 0), c + cv::Point(arm, 0), cv::Scalar(0, 0, 0), 1, cv::LINE_AA, kShift);
        cv::line(out, c - cv::Point(0, arm), c + cv::Point(0, arm), cv::Scalar(0, 0, 0), 1, cv::LINE_AA, kShift);
        if (b.colour_class >= 0 && b.colour_class < static_cast<int>(set.size())) {
            const cv::Point at(static_cast<int>(b.centre.x()) + 8, static_cast<int>(b.centre.y()) - 8);
            cv::putText(out, set[b.colour_class].name, at, cv::FONT_HERSHEY_SIMPLEX, 0.35, ink, 1, cv::LINE_AA);
        }
    }
    return out;
}

void write_detection_debug_images(const std::filesystem::path& dir, const std::string& stem, const cv::Mat& bgr,
                                  const std::vector<Blob>& blobs, const MarkerDetector& detector) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error("cannot create debug folder " + dir.string() + ": " + ec.message());
    write_image(dir / (stem + "_classes.png"), draw_class_mask(bgr, detector));
    write_image(dir / (stem + "_centres.png"), draw_detections(bgr, blobs, detector));
}

}  // namespace huecap
