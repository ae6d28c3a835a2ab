#include "huecap/render/overlay.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace huecap::render {

void draw_overlay(cv::Mat& image, const std::vector<std::string>& lines) {
    if (lines.empty() || image.empty()) return;
    const double scale = std::max(0.35, image.rows / 1100.0);
    const int thickness = image.rows >= 600 ? 2 : 1;
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    int baseline = 0, width = 0;
    const int line_height = cv::getTextSize("Ag", font, scale, thickness, &baseline).height + baseline + 6;
    for (const auto& l : lines) width = std::max(width, cv::getTextSize(l, font, scale, thickness, &baseline).width);
    const int pad = 6;
    cv::Rect box(pad, pad, std::min(width + 2 * pad, image.cols - pad),
                 std::min(line_height * static_cast<int>(lines.size()) + pad, image.rows - pad));
    cv::Mat roi = image(box);
    cv::Mat shade(roi.size(), roi.type(), cv::Scalar(20, 20, 20));
    cv::addWeighted(roi, 0.45, shade, 0.55, 0.0, roi);
    for (std::size_t i = 0; i < lines.size(); ++i)
        cv::putText(image, lines[i], cv::Point(2 * pad, pad + line_height * static_cast<int>(i + 1) - baseline - 2),
                    font, scale, cv::Scalar(245, 245, 245), thickness, cv::LINE_AA);
}

}  // namespace huecap::render
