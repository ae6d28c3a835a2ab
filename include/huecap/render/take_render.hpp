#pragma once
// Viewer renders of a whole take (a skeleton clip or a marker take): a camera that frames the
// whole take or follows the root, the body, coloured markers, joint trails, and an overlay with
// frame number, time and bend angles. `huecap render` and the demo's preview use it.
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/import/character.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/render/camera.hpp"
#include "huecap/render/renderer.hpp"

namespace huecap::render {

// 4x MSAA, spheres up to 24 segments, markers' outlines as close as the other shapes' (a
// viewer does not measure them), the layered pass (RenderQuality::layered).
inline RenderQuality viewer_quality() {
    RenderQuality q;
    q.sphere_segments = 24;
    q.marker_outline_px = q.shape_outline_px;
    q.layered = true;
    return q;
}

struct TakeRenderOptions {
    int width = 1280, height = 720;
    ViewOptions view;
    bool follow_root = false;     // camera moves with the root (else frames the whole take)
    int first = 0, last = -1, every = 1;  // frame range (0-based, last inclusive; -1 = end)
    std::vector<std::string> trail_joints;  // joint or marker names
    double trail_seconds = 1.0;
    bool overlay = true;
    std::vector<std::string> angles;  // bend angle names for the overlay ("l_knee_flexion", ...)
    RenderQuality quality = viewer_quality();
    Colour background{0.86f, 0.88f, 0.91f};
    // A character with skinned meshes: drawn deformed by the clip (joints matched by name,
    // skinned_mesh.hpp) instead of the stick figure. Null or mesh-less: the stick figure.
    std::shared_ptr<const Character> character;
};

class TakeRenderer {
public:
    // Throws Error when the take is empty, a trail or angle name is unknown.
    TakeRenderer(const Clip& clip, const TakeRenderOptions& options);
    TakeRenderer(const MarkerSequence& markers, const TakeRenderOptions& options);
    ~TakeRenderer();

    int frame_count() const { return static_cast<int>(frames_.size()); }
    int source_frame(int i) const { return frames_.at(i); }
    double rate() const;
    cv::Mat render(int i);

private:
    void init();
    std::vector<Eigen::Vector3d> points(int frame) const;  // joints or markers

    std::optional<Clip> clip_;
    std::optional<MarkerSequence> markers_;
    TakeRenderOptions options_;
    std::vector<int> frames_;
    Renderer renderer_;
    Camera camera_;
    Eigen::Vector3d framed_root_ = Eigen::Vector3d::Zero();
    Ground ground_;  // under the whole take (a camera that stands still keeps its backdrop)
    std::vector<int> trails_;
    std::vector<int> character_joints_;  // per character joint, the clip joint driving it
    std::vector<Colour> point_colours_;
    struct Angles;
    std::unique_ptr<Angles> angles_;
};

}  // namespace huecap::render
