#pragma once
// A marker found in one image: what detection hands to stereo matching.
#include <Eigen/Core>

namespace huecap {

// Pixel coordinates follow OpenCV: x right, y down, the centre of pixel (0, 0) at (0, 0).
struct Blob {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    int colour_class = -1;   // index into the detector's colour classes
    double area = 0.0;       // pixels (coverage-weighted), of the visible part
    // The whole disc's radius (pixels) and the share of it that is visible: below 1 when part of
    // the marker is hidden and its centre and radius come from the visible outline.
    double radius = 0.0;
    double visible_fraction = 1.0;
    // The coverage-weighted centroid of the visible part minus `centre`: zero unless the centre
    // came from the partial-disc fit. Two views that see the same part of a ball give centroids
    // with the same bias, which cancels in the disparity (see CaptureSession).
    Eigen::Vector2d centroid_offset = Eigen::Vector2d::Zero();
    double confidence = 0.0; // 0..1
    // sqrt(minor / major) of the blob's second moments: 1 for a disc.
    double roundness = 0.0;
    // The blob reaches the image border: part of the marker is outside, so its centre is biased.
    bool clipped = false;
    // One of two same-colour markers that were merged into one blob, separated by shape.
    bool split = false;
    // Less round than one marker and not separated by the split: same-colour markers merged (a
    // head and neck one above the other). Its centre is the visible centroid; a point the
    // cameras saw, never one marker (CaptureSession keeps it as an unlabelled point).
    bool merged = false;
};

}  // namespace huecap
