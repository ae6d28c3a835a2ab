#pragma once
// Synthetic stereo capture: an actor (neutral mannequin) wearing the paper15 colour markers,
// filmed by both cameras of a stereo rig, with the ground truth kept. The cameras draw through
// the rig's own intrinsics and poses, so a truth marker projects (huecap::project) onto the
// pixel where its ball is drawn. Markers are balls centred on the joint centres (as paper15
// defines them) and bones narrow to a thin neck near a ball, so a ball's visible centroid is its
// centre unless another body part passes in front; how much of each ball each camera sees is
// measured and written with the truth.
#include <filesystem>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/render/renderer.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/synth/visibility.hpp"

namespace huecap::synth {

struct SynthOptions {
    // The rig; when `place_rig` is set its pose is replaced by one at camera_height looking at
    // the actor's path.
    StereoRig rig = StereoRig::paper();
    bool place_rig = true;
    double camera_height = 1.1;  // metres
    // The actor's path is turned and moved so its middle is `distance` in front of the rig and
    // it runs towards the cameras at `approach_deg` off the optical axis, its depth range held
    // within [near, far] as far as the path allows.
    bool place_actor = true;
    double distance = 6.0;
    double approach_deg = 30.0;
    double near_m = 4.3, far_m = 8.0;
    double body_height = 1.75;   // a motion from another skeleton is scaled to this height
    double marker_radius = 0.045;
    // The suit the actor wears: a marker set whose markers sit on body roles (paper15, limbs16),
    // painted in its colours.
    std::string marker_set = "paper15";
    double rate = 30.0;          // output frames per second (source frames are picked, not blended)
    double max_seconds = 0.0;    // 0: the whole motion
    // Image formation.
    render::RenderQuality quality{4, 1, 32};
    double noise_sigma = 0.0;    // sensor noise, 8-bit levels (Gaussian, per channel)
    double blur_sigma_px = 0.0;  // optical blur
    bool clutter = false;        // boxes of random colours behind the actor
    unsigned seed = 1;
};

struct SynthFrame {
    cv::Mat left, right;  // BGR
};

// What the take is made from, before any image is drawn.
struct SynthPlan {
    StereoRig rig;
    Clip motion;                    // the source motion, scaled and placed in the world
    MarkerSequence truth;           // paper15 marker (ball centre) positions, metres
    std::vector<int> marker_joint;  // per truth marker: its joint in `motion`
    std::vector<int> source_frames; // per output frame: the source frame drawn
};

// Maps the motion onto paper15 markers (by joint name: paper15, CMU, Mixamo and common
// spellings) and places it. Throws Error when a paper15 marker has no joint.
SynthPlan plan_synth(const Clip& motion, const SynthOptions& options);

// The placed motion at the output frames and rate (what truth.bvh holds).
Clip truth_clip(const SynthPlan& plan);

// Mean depth of the truth markers along the rig's axis (metres): where the eq. 11 depth
// resolution of the take is read.
double mean_marker_depth_m(const SynthPlan& plan);

class SynthRenderer {
public:
    SynthRenderer(const SynthPlan& plan, const SynthOptions& options);
    ~SynthRenderer();
    int frame_count() const { return static_cast<int>(plan_.source_frames.size()); }
    // Both views of output frame i, with the visible fraction of each truth marker in each view.
    SynthFrame render(int i, std::vector<render::MarkerVisibility>* left_visibility = nullptr,
                      std::vector<render::MarkerVisibility>* right_visibility = nullptr);

private:
    const SynthPlan& plan_;
    SynthOptions options_;
    render::Renderer renderer_;
    struct Extras;
    std::unique_ptr<Extras> extras_;
};

struct SynthOutput {
    bool video = true;   // left.mp4 / right.mp4; false: left/ and right/ PNG sequences
    int crf = 12;        // video compression (x264 CRF; 0 lossless)
    std::function<void(int done, int total)> progress;
};

struct SynthSummary {
    int frames = 0;
    double seconds = 0.0;
    double mean_depth_m = 0.0;         // of the truth markers, along the rig's axis
    double visible_fraction = 0.0;     // of marker samples seen (>= 90 %) in both views
    TakeVisibility visibility;         // how much of each truth marker each camera saw
};

// Writes left.mp4, right.mp4 (or PNG folders), rig.json, truth_markers.trc, truth.bvh and
// truth_visibility.csv (frame, marker, fraction seen by each camera) into `folder`.
SynthSummary write_synth_take(const SynthPlan& plan, const SynthOptions& options,
                              const SynthOutput& output, const std::filesystem::path& folder);

}  // namespace huecap::synth
