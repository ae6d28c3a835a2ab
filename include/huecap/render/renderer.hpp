#pragma once
// Off-screen OpenGL renderer on OSMesa (no display, no GPU): a 3.3 core context with shaders,
// multisampled framebuffer, optional supersampling, read back as an 8-bit BGR image (OpenCV's
// order, ready for cv::imwrite and video writers). One Renderer per thread.
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "huecap/render/camera.hpp"
#include "huecap/render/scene.hpp"

namespace huecap::render {

struct RenderQuality {
    int msaa_samples = 4;  // 1 (off), 2 or 4 on llvmpipe
    int supersample = 1;   // render s times larger and average s x s blocks (area filter)
    // The finest tessellation of spheres and capsules (segments around). Each round shape is
    // drawn at the coarsest level whose polygonal outline stays within a tolerance of the true
    // circle at the size it appears (pixels of the output image), and never finer than this:
    // tight for markers (a detector takes their sub-pixel centres), looser for the rest, below
    // what 4x anti-aliasing resolves.
    int sphere_segments = 32;
    double marker_outline_px = 0.1;
    double shape_outline_px = 0.25;
    // Viewer pictures: the background and ground drawn once per camera and kept (the ground's
    // grid lines and far edge anti-aliased in its shader), the shapes drawn only inside the
    // rectangle they cover, at 2 x 2 the size when msaa_samples > 1 (averaged: anti-aliasing as
    // good as 4x MSAA, which costs llvmpipe three times as much per triangle), and laid over that
    // backdrop. The whole-frame pass's picture to a few levels, at a fraction of its cost while
    // the camera stands still. Renders that count marker visibility take the whole-frame pass.
    bool layered = false;
};

// Per marker sphere (in Scene::spheres order, markers only): how much of it the camera sees.
struct MarkerVisibility {
    double visible_pixels = 0.0;  // not hidden by anything else in the scene
    double total_pixels = 0.0;    // its whole silhouette inside the image
    double fraction() const { return total_pixels > 0 ? visible_pixels / total_pixels : 0.0; }
};

class Renderer {
public:
    // Creates the OSMesa context. Throws Error when OSMesa or the shaders fail.
    explicit Renderer(const RenderQuality& quality = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Draws the scene through the camera: a camera.height x camera.width CV_8UC3 BGR image.
    cv::Mat render(const Scene& scene, const Camera& camera);
    // The same, and in the same pass how much of each marker sphere the picture shows: counted
    // on the anti-aliasing samples and given in output pixels (a sample counts 1 / samples), so
    // the fractions match marker_visibility's to sampling noise at a fraction of its cost.
    cv::Mat render(const Scene& scene, const Camera& camera, std::vector<MarkerVisibility>* visibility);
    // Counts each marker sphere's visible and whole silhouette pixels (at the camera's size,
    // without anti-aliasing), with occlusion queries.
    std::vector<MarkerVisibility> marker_visibility(const Scene& scene, const Camera& camera);

    const RenderQuality& quality() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace huecap::render
