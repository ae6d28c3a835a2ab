#pragma once
// Pictures that show why a marker was found or missed (`huecap capture --debug-frames DIR`).
#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "huecap/detect/marker_detector.hpp"

namespace huecap {

// Each pixel painted with its class's display colour (dark grey where no class accepts it).
cv::Mat draw_class_mask(const cv::Mat& bgr, const MarkerDetector& detector);
// The image with each blob's centre (cross), extent (circle of equal area) and class name;
// clipped blobs dashed grey.
cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Blob>& blobs, const MarkerDetector& detector);
// Writes DIR/STEM_classes.png and DIR/STEM_centres.png (creating DIR); throws huecap::Error when
// a file cannot be written.
void write_detection_debug_images(const std::filesystem::path& dir, const std::string& stem, const cv::Mat& bgr,
                                  const std::vector<Blob>& blobs, const MarkerDetector& detector);

}  // namespace huecap
