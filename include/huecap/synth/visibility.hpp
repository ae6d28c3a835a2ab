#pragma once
// How much of each truth marker's ball each camera of a synthetic take saw, frame by frame, and
// the one count of how many of the samples both cameras saw a capture found: what the demo, the
// synth summary and the end-to-end tests report.
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/render/camera.hpp"
#include "huecap/render/renderer.hpp"

namespace huecap::synth {

struct TakeVisibility {
    int markers = 0;                  // truth markers per frame
    std::vector<double> left, right;  // frame-major (frame * markers + marker): fraction seen, 0..1

    // Appends one frame (one entry per truth marker in each view; Error when the counts differ).
    void add_frame(const std::vector<render::MarkerVisibility>& left_view,
                   const std::vector<render::MarkerVisibility>& right_view);
    int frame_count() const { return markers > 0 ? static_cast<int>(left.size()) / markers : 0; }
    bool seen_by_both(int frame, int marker, double fraction) const;
    // Of all samples, the share both cameras saw at least `fraction` of.
    double share_seen_by_both(double fraction) const;
};

// The share of a ball's image (the disc of radius fx * radius / depth round its projected
// centre) that falls inside the camera's image: 0 behind the camera. The renderer counts only
// the pixels inside the image, so a ball half out of the frame would count as wholly seen; the
// synthetic take scales its visibility by this (SynthRenderer::render).
double ball_share_in_image(const render::Camera& camera, const Eigen::Vector3d& centre, double radius);

// `v` of a ball `share_in_image` of whose disc lies inside the image: its whole silhouette
// (total_pixels) taken as what the image holds over that share, so fraction() counts the part
// outside the image as not seen.
void count_outside_image_as_hidden(render::MarkerVisibility& v, double share_in_image);

struct VisibleCount {
    long visible = 0;  // truth samples both cameras saw at least the asked fraction of
    long found = 0;    // of those, captured under their own name
    long unlabelled = 0;  // of the others, left as an unlabelled point (*N) at the marker (unlabelled_at)
    double found_fraction() const { return visible > 0 ? double(found) / visible : 0.0; }
};

// Whether `at` lies nearer another truth marker of `frame` than marker `own` (the truth's
// missing samples left out): a captured sample of `own` there is mislabelled.
bool nearer_another_marker(const MarkerSequence& truth, int frame, int own, const Eigen::Vector3f& at);

// Whether an unlabelled point (*N) of `captured` lies at truth marker `marker` in `frame`: within
// 10 cm of it and nearer it than any other truth marker.
bool unlabelled_at(const MarkerSequence& captured, const MarkerSequence& truth, int frame, int marker);

// Frames matched by index, markers by name; truth markers the capture does not name count as
// not found.
VisibleCount count_visible(const MarkerSequence& captured, const MarkerSequence& truth, const TakeVisibility& seen,
                           double fraction);

}  // namespace huecap::synth
