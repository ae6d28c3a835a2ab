#pragma once
// The chain on a synthetic take, in memory (no video codec in between): each frame drawn,
// detected in both views, linked, triangulated and tracked with the marker set's tracker model,
// with how much of each truth marker each camera saw; then solved and judged against the truth.
#include <functional>
#include <vector>

#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/synth/accuracy.hpp"
#include "huecap/synth/synth.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/synth/visibility.hpp"

namespace huecap::test {

struct SynthCapture {
    MarkerSequence captured;
    synth::TakeVisibility seen;  // how much of each truth marker each camera saw
};

// `on_frame` (optional) sees the frame's index, the capture and the visibility so far after each frame.
inline SynthCapture capture_synth_take(const synth::SynthPlan& plan, const synth::SynthOptions& options,
                                       const MarkerSet& set,
                                       const std::function<void(int, const StereoCapture&, const synth::TakeVisibility&)>& on_frame = {}) {
    synth::SynthRenderer renderer(plan, options);
    StereoCaptureOptions capture_options;
    capture_options.session.tracker.rate = plan.truth.rate;
    StereoCapture capture(plan.rig, set, default_marker_colours(), capture_options);
    SynthCapture out;
    std::vector<render::MarkerVisibility> lv, rv;
    for (int i = 0; i < renderer.frame_count(); ++i) {
        const synth::SynthFrame frame = renderer.render(i, &lv, &rv);
        capture.add_frame(frame.left, frame.right);
        out.seen.add_frame(lv, rv);
        if (on_frame) on_frame(i, capture, out.seen);
    }
    out.captured = capture.result().markers;
    return out;
}

// The whole chain on paper15, judged: what the end-to-end tests assert on.
struct SynthChain {
    SynthCapture capture;
    long visible = 0, found = 0;  // truth samples wholly (95 %) seen by both cameras, and those captured
    synth::MarkerAccuracy markers;
    synth::MotionAccuracy motion;
    double depth_m = 0.0;              // mean actor depth
    double depth_resolution_mm = 0.0;  // eq. 11 there
};

inline SynthChain run_synth_chain(const synth::SynthPlan& plan, const synth::SynthOptions& options) {
    SynthChain out;
    const MarkerSet set = find_marker_set("paper15");
    out.capture = capture_synth_take(plan, options, set);
    const SolveResult solved = solve_markers(out.capture.captured, set, find_skeleton_template("paper15"));
    const synth::ChainAccuracy judged = synth::judge_synth_take(plan, out.capture.seen, out.capture.captured, solved.clip, 0.95);
    out.visible = judged.visible.visible;
    out.found = judged.visible.found;
    out.markers = judged.markers;
    out.motion = judged.motion;
    out.depth_m = judged.depth_m;
    out.depth_resolution_mm = 1000 * judged.depth_resolution_m;
    return out;
}

}  // namespace huecap::test
