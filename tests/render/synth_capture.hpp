#pragma once
// The chain on a synthetic take, in memory (no video codec in between): each frame drawn,
// detected in both views, linked, triangulated and tracked with the marker set's tracker model,
// with how much of each truth marker each camera saw; then solved and judged against the truth.
#include <vector>

#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/render/accuracy.hpp"
#include "huecap/render/synth.hpp"
#include "huecap/solve/solve.hpp"

namespace huecap::test {

struct SynthCapture {
    MarkerSequence captured;
    // Per output frame, per truth marker: the fraction of its ball each camera saw.
    std::vector<std::vector<double>> left_seen, right_seen;

    // Truth samples whose ball both cameras saw at least `fraction` of.
    bool seen_by_both(int frame, int marker, double fraction) const {
        return left_seen[frame][marker] >= fraction && right_seen[frame][marker] >= fraction;
    }

    struct Visible {
        long visible = 0, found = 0;  // truth samples both cameras saw, and those captured
    };
    // Over the truth samples both cameras saw at least `fraction` of: how many were captured
    // under their own name.
    Visible count_visible(const MarkerSequence& truth, double fraction) const {
        Visible v;
        for (int f = 0; f < truth.frame_count(); ++f)
            for (int m = 0; m < truth.marker_count(); ++m) {
                if (!seen_by_both(f, m, fraction)) continue;
                ++v.visible;
                const int c = captured.find(truth.names[m]);
                if (c >= 0 && !captured.is_missing(f, c)) ++v.found;
            }
        return v;
    }
};

inline SynthCapture capture_synth_take(const render::SynthPlan& plan, const render::SynthOptions& options,
                                       const MarkerSet& set) {
    render::SynthRenderer synth(plan, options);
    StereoCaptureOptions capture_options;
    capture_options.session.tracker.rate = plan.truth.rate;
    StereoCapture capture(plan.rig, set, default_marker_colours(), capture_options);
    SynthCapture out;
    std::vector<render::MarkerVisibility> lv, rv;
    for (int i = 0; i < synth.frame_count(); ++i) {
        const render::SynthFrame frame = synth.render(i, &lv, &rv);
        capture.add_frame(frame.left, frame.right);
        out.left_seen.emplace_back();
        out.right_seen.emplace_back();
        for (const auto& v : lv) out.left_seen.back().push_back(v.fraction());
        for (const auto& v : rv) out.right_seen.back().push_back(v.fraction());
    }
    out.captured = capture.result().markers;
    return out;
}

// The whole chain on paper15, judged: what the end-to-end tests assert on.
struct SynthChain {
    SynthCapture capture;
    long visible = 0, found = 0;  // truth samples wholly (95 %) seen by both cameras, and those captured
    render::MarkerAccuracy markers;
    render::MotionAccuracy motion;
    double depth_m = 0.0;              // mean actor depth
    double depth_resolution_mm = 0.0;  // eq. 11 there
};

inline SynthChain run_synth_chain(const render::SynthPlan& plan, const render::SynthOptions& options) {
    SynthChain out;
    const MarkerSet set = find_marker_set("paper15");
    out.capture = capture_synth_take(plan, options, set);
    const SynthCapture::Visible seen = out.capture.count_visible(plan.truth, 0.95);
    out.visible = seen.visible;
    out.found = seen.found;
    out.depth_m = render::mean_marker_depth_m(plan);
    out.depth_resolution_mm = 1000 * render::depth_resolution_m(plan.rig.disparity_constant(), out.depth_m);
    out.markers = render::compare_markers(out.capture.captured, plan.truth);
    const SolveResult solved = solve_markers(out.capture.captured, set, find_skeleton_template("paper15"));
    out.motion = render::compare_with_synth_truth(solved.clip, plan);
    return out;
}

}  // namespace huecap::test
