#pragma once
// Text drawn over a rendered frame (frame number, time, bend angles), top-left, on a translucent
// box so it reads on any background.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace huecap::render {

void draw_overlay(cv::Mat& image, const std::vector<std::string>& lines);

}  // namespace huecap::render
