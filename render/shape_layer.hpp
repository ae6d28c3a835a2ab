#pragma once
// The shapes of a scene as a layer over a backdrop (background and ground, drawn once per
// camera): the rectangle of the image the shapes can cover, and how the layer, anti-aliased on
// a transparent background, is laid over the backdrop. No OpenGL here.
#include <limits>
#include <opencv2/core/mat.hpp>

#include "huecap/render/camera.hpp"
#include "huecap/render/scene.hpp"

namespace huecap::render::detail {

// The pixels (of an image `scale` times the camera's size) that the scene's spheres, capsules,
// trails, boxes and meshes can touch, with `margin_px` to spare, clipped to the image: each
// shape's bounding box in camera coordinates projected by its corners. The whole image when a
// shape reaches the near plane; an empty rectangle when nothing is in view. With `below`, only
// the shapes that reach lower than that height (world y).
cv::Rect shape_screen_rect(const Scene& scene, const Camera& camera, int scale, int margin_px = 2,
                           double below = std::numeric_limits<double>::infinity());

// Lays `layer` (BGRA, colour premultiplied by coverage alpha, as a multisample resolve of shapes
// drawn over a transparent clear gives) over the BGR `backdrop`, in place:
// backdrop = layer + (1 - alpha) backdrop, rounded to the nearest level.
void lay_over(cv::Mat& backdrop, const cv::Mat& layer);

}  // namespace huecap::render::detail
