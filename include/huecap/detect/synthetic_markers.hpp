#pragma once
// Synthetic marker images with exact ground truth, for tests and benchmarks of the detector:
// shaded spheres seen through a pinhole camera, drawn as discs whose per-pixel coverage is
// integrated analytically (so the true centre and area of what is drawn are known exactly),
// over a background with neutral and skin-coloured bodies, plus Gaussian noise.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "huecap/detect/marker_colours_file.hpp"

namespace huecap {

struct SyntheticSphere {
    Eigen::Vector3d centre_mm;  // camera frame: x right, y down, z forward
    double radius_mm = 20.0;
    std::array<std::uint8_t, 3> srgb{255, 255, 255};  // R, G, B at full brightness
    int colour_class = -1;                            // the class it should be found as; -1 distractor
};

// A shaded ellipse standing for the actor's body or a prop (neutral or skin-coloured).
struct SyntheticBody {
    Eigen::Vector2d centre_px{0, 0};
    Eigen::Vector2d semi_axes_px{50, 100};
    double angle_rad = 0.0;
    std::array<std::uint8_t, 3> srgb{128, 128, 128};
};

struct SyntheticImageSpec {
    int width = 640, height = 480;
    double focal_px = 800.0;
    Eigen::Vector2d principal_px{319.5, 239.5};
    std::array<std::uint8_t, 3> background{110, 110, 110};
    std::vector<SyntheticBody> bodies;
    // Drawn over the spheres (a limb in front of a marker); the truth ignores them.
    std::vector<SyntheticBody> occluders;
    std::vector<SyntheticSphere> spheres;
    Eigen::Vector3d light_dir{-0.45, -0.55, -0.7};  // towards the light, camera frame
    double min_brightness = 0.3;                     // the unlit side of every sphere and body
    double noise_sigma = 3.0;                        // 8-bit units, per channel
    std::uint32_t seed = 1;
};

struct SyntheticMarkerTruth {
    Eigen::Vector2d centre_px;  // the drawn disc's exact centre (also when clipped by the border)
    // Sum of coverage x pixel centre over sum of coverage, inside the image: what a perfect
    // coverage-weighted centroid gives (within 0.02 px of centre_px for an unclipped disc).
    Eigen::Vector2d coverage_centroid_px;
    double radius_px = 0.0;
    double visible_area_px = 0.0;
    int colour_class = -1;
    bool clipped = false;  // the disc reaches outside the image
};

// Area of the disc (centre c, radius r) inside the axis-aligned box [x0, x1] x [y0, y1], exact.
double disc_box_area(const Eigen::Vector2d& c, double r, double x0, double y0, double x1, double y1);

// Draws the spec (8-bit BGR); truth gets one entry per sphere that is at least partly visible,
// distractors included (colour_class -1).
cv::Mat render_synthetic_markers(const SyntheticImageSpec& spec, std::vector<SyntheticMarkerTruth>* truth = nullptr);

struct RandomSceneOptions {
    int markers = 16;            // markers of the colour classes, spread over a grid
    int distractors = 8;         // spheres of similar but wrong hue (orange, azure, violet...)
    int edge_markers = 3;        // markers placed across the image border
    double min_radius_px = 3.0, max_radius_px = 14.0;
    bool bodies = true;          // a grey torso, skin-coloured limbs and a dark shadow
};

// A random scene: markers in the set's display colours, distractors, bodies, deterministic in seed.
SyntheticImageSpec random_marker_scene(const MarkerColourSet& colours, int width, int height, std::uint32_t seed,
                                       const RandomSceneOptions& options = {});

// Colours close to the marker classes but outside their windows (sRGB).
std::vector<std::array<std::uint8_t, 3>> distractor_colours();

}  // namespace huecap
