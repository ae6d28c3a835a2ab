#pragma once
// A marker found in one image: what detection hands to stereo matching.
#include <Eigen/Core>

namespace huecap {

// Pixel coordinates follow OpenCV: x right, y down, the centre of pixel (0, 0) at (0, 0).
struct Blob {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    int colour_class = -1;   // index into the detector's colour classes
    double area = 0.0;       // pixels
    double confidence = 0.0; // 0..1
};

}  // namespace huecap
