#pragma once
// Frame-by-frame labelling of triangulated colour points into named markers.
//
// Per frame, per colour class:
// 1. markers tracked in the last few frames are predicted (constant velocity) and matched to
//    that class's points by one minimum-cost assignment with a gate around each prediction;
// 2. markers lost for longer (or never seen) are predicted from where they were last seen,
//    carried along by the body's motion since then (or, never seen, from the rest pose placed
//    on the labelled markers), and matched to the points step 1 left over, with a wider gate;
// 3. with no marker tracked at all (the first frame, or after losing everyone) the rest pose
//    is aligned to the cloud (align_template);
// 4. every frame, the labels are checked against the body (BodyCheck: bone lengths, order
//    along each chain, left and right): a clearly better assignment of same-colour points
//    replaces the tracked one, so a swap lasts only until the body shows it.
// A marker with no point inside its gate is a gap (NaN) for that frame: occlusions become gaps,
// never another marker's point; a point two same-colour markers could claim about equally well
// is given to neither; a marker found again at the wrong distance from a marker on the same
// bone (learnt as the take goes) is left a gap. Each sample gets a confidence in (0, 1]: the point's detector
// confidence times how well it agrees with the prediction; re-acquired and first-frame samples
// get at most half.
#include <cmath>
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/track/body_check.hpp"
#include "huecap/track/template_alignment.hpp"
#include "huecap/track/tracker_model.hpp"

namespace huecap {

struct TrackerOptions {
    double rate = 30.0;  // frames per second of the take
    // Gate around a constant-velocity prediction: gate_m plus depth_sigma_px eq. 11 steps (the
    // measurement's own depth uncertainty) plus growth_m_s per second since last seen plus
    // speed_gate times the marker's speed (per frame interval) plus how far accel_m_s2 moves a
    // marker off its straight line over the time predicted (half a t^2): the gates scale with
    // the frame interval, so 3 frames per second and 30 work alike.
    double gate_m = 0.10;
    double depth_sigma_px = 0.5;
    double growth_m_s = 0.9;
    double speed_gate = 0.5;
    double accel_m_s2 = 20.0;        // a limb swung hard; the body check sorts out what it lets in
    int coast_frames = 3;            // frames a track is predicted by its velocity before it counts as lost
    double reacquire_gate_m = 0.30;  // gate for lost markers (plus the acceleration term)
    double max_speed_m_s = 8.0;      // velocities are clamped to this
    // A point matched to one marker is dropped (both get a gap) when an unmatched marker of
    // the same colour has it within twice its gate and the matched marker's prediction is not at
    // least this much closer (distance ratio).
    double ambiguity_ratio = 0.6;
    // A point whose blob is this much larger than a typical marker's (FramePoint::size_ratio)
    // with an unmatched marker of its colour that near is two markers merged: nobody's, whatever
    // the distances, and the body check may not give it out either.
    double merged_size_ratio = 1.06;
    // Markers on one bone keep their distance. A pair whose distance has varied by less than
    // rigid_max_std_m over rigid_min_frames frames is rigid; a marker found again after a gap
    // is not taken when its point is further than max(rigid_tolerance_m, 4 standard deviations)
    // from the distance of a rigid partner on its bone (a marker and its parent, or two children
    // of one marker), or from more rigid partners off its bone than it keeps: a same-coloured
    // marker elsewhere on the body, such as a hand passing the head. (Pairs off one bone are
    // rigid only while the body holds still, so one of them alone does not refuse a point.)
    // rigid_min_frames 0 turns this off.
    double rigid_max_std_m = 0.03;
    int rigid_min_frames = 15;
    double rigid_tolerance_m = 0.12;
    AlignmentOptions alignment;
    BodyCheckOptions body_check;  // body_check.enabled false: frame-to-frame labels only
    // Start (or restart) needs the alignment to label at least min_start_markers markers and
    // this fraction of the frame's points of the model's colours (a side-on take never shows
    // more than half the body to both cameras).
    int min_start_markers = 5;
    double min_start_fraction = 0.6;
};

struct TrackedFrame {
    std::vector<Eigen::Vector3f> positions;  // per marker; NaN for a gap
    std::vector<float> confidence;           // per marker; NaN for a gap
    std::vector<int> point_of_marker;        // per marker: index into the frame's points, or -1
    std::vector<char> repaired;              // per marker: label changed by the body check
};

class MarkerTracker {
public:
    // Throws Error when the model is invalid.
    MarkerTracker(TrackerModel model, TrackerOptions options = {});

    // Labels the next frame's points.
    TrackedFrame track(const std::vector<FramePoint>& points);

    const TrackerModel& model() const { return model_; }
    int frames_tracked() const { return frame_; }
    const BodyCheck& body_check() const { return body_check_; }
    double body_scale() const { return scale_; }

private:
    struct Track {
        bool ever_seen = false;
        int missing = 0;  // frames since last seen
        Eigen::Vector3d position = Eigen::Vector3d::Zero();  // last seen
        Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // per frame
        Eigen::Vector3d body_at_last_seen = Eigen::Vector3d::Zero();
    };

    // How the distance between two markers has varied (Welford's running mean and variance).
    struct PairDistance {
        int frames = 0;
        double mean = 0.0, m2 = 0.0;
        double std_dev() const { return frames > 1 ? std::sqrt(m2 / (frames - 1)) : 0.0; }
    };

    TrackedFrame start(const std::vector<FramePoint>& points);
    // The stage-1 gate (before the point's depth term) of a marker tracked until `missing`
    // frames ago, and the wider gate of a lost one.
    double track_gate(const Track& t) const;
    double reacquire_gate() const;
    // Runs the body check on `frame`'s labels and applies what it changes (a moved label gets
    // the confidence of a re-acquired one); learns the bone lengths from the result.
    // `steady`: per marker, labelled in stage 1 and seen in the last frame too. The trunk's
    // placement comes from the rest pose fitted to the trunk's labels.
    // `merged`: per point, refused as two merged markers (never given to one).
    // Where the rest pose placed on the frame's trunk labels (midline markers, shoulders, hips)
    // puts every marker, or empty when they do not agree on a placement (rms above the body
    // check's placed_tolerance_m, with one label left out if that makes them agree). With four
    // trunk labels, two of them off the midline, the placement's yaw and scale are fitted; with
    // fewer, the body's facing and size from earlier frames are kept and two labels will do. A
    // trunk that does not fit upright is tried pitched (a bow, a lean).
    std::vector<Eigen::Vector3d> place_trunk(const TrackedFrame& frame) const;
    void check_body(TrackedFrame& frame, const std::vector<FramePoint>& points, const std::vector<char>& steady,
                    const std::vector<char>& merged);
    // Drops the labels of markers found again (`found_again`) that break a rigid pair's
    // distance, then learns the pair distances from the labels kept.
    void check_rigid_pairs(TrackedFrame& frame, const std::vector<char>& found_again);

    TrackerModel model_;
    TrackerOptions options_;
    BodyCheck body_check_;
    double scale_ = 1.0;  // the body's size over the rest pose's (from the start alignment)
    std::vector<Track> tracks_;
    std::vector<PairDistance> pairs_;  // n x n, [a * n + b] with a < b
    std::vector<char> one_bone_;       // n x n as pairs_: the pair is on one bone or segment
    Eigen::Vector3d body_ = Eigen::Vector3d::Zero();  // accumulated body translation
    Eigen::Vector3d body_velocity_ = Eigen::Vector3d::Zero();  // per frame
    int frame_ = 0;
};

// A whole take at once: one MarkerSequence (names from the model, confidence in residuals,
// source_format "capture").
MarkerSequence track_take(const TrackerModel& model, const std::vector<std::vector<FramePoint>>& frames,
                          const TrackerOptions& options = {});

// Appends one tracked frame to a sequence whose names are the model's (resizes by one frame).
void append_frame(MarkerSequence& sequence, const TrackedFrame& frame);

}  // namespace huecap
