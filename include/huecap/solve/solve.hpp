#pragma once
// The whole solve: markers -> (low-pass) -> joint targets -> gap filling -> bone calibration ->
// per-frame IK -> Clip, bend angles and fit report. The CLI's `huecap solve` is this plus files.
#include <functional>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/solve/bend_angles.hpp"
#include "huecap/solve/fit_report.hpp"
#include "huecap/solve/foot_contacts.hpp"
#include "huecap/solve/gap_filling.hpp"
#include "huecap/solve/hidden_hinges.hpp"
#include "huecap/solve/ik_solver.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "huecap/solve/target_uncertainty.hpp"
#include "huecap/solve/temporal_solve.hpp"
#include "huecap/solve/unlabelled_tracks.hpp"

namespace huecap {

struct SolveOptions {
    double lowpass_hz = 0.0;        // Butterworth zero-phase cutoff on the markers; 0 = off
    double max_gap_seconds = 0.5;   // longest gap bridged by interpolation
    int max_gap_frames = -1;        // when >= 0, overrides max_gap_seconds
    bool calibrate = true;          // fit bone lengths (to the static trial when one is given)
    bool fit_segment_shapes = true; // with calibrate: fit the shapes of segments with several targeted joints
    int threads = 1;                // 0 = all hardware threads
    IkOptions ik;
    TemporalOptions temporal;       // the temporal solve after the per-frame IK (on by default)
    // Where the markers come from a stereo capture: each target weighed by its covariance (far
    // less sure along its depth than across it). Empty: isotropic weights, the noise estimated.
    std::optional<StereoUncertainty> stereo;
    ContactOptions contacts;        // stance detection and planted feet (automatic: for captures)
    UnlabelledTrackOptions unlabelled;  // unlabelled tracks taken back into a labelled marker's gaps
    HiddenHingeOptions hidden_hinges;  // with the temporal solve: a hidden knee or elbow bent from what is known
    std::function<void(int done, int total)> progress;  // called now and then from the caller's thread
};

struct SolveResult {
    Clip clip;
    SkeletonTemplate skeleton;      // the template with calibrated bone lengths
    JointTargets targets;           // after filtering and gap filling
    BendAngles angles;
    FitReport report;
    FootContacts contacts;          // the stance track (empty feet when contacts were off)
};

// Throws Error naming what is missing: unknown markers, a joint the set cannot define, a take
// with no usable frame.
SolveResult solve_markers(const MarkerSequence& markers, const MarkerSet& set, const SkeletonTemplate& skeleton,
                          const SolveOptions& options = {}, const MarkerSequence* static_trial = nullptr);

// The per-frame IK over a whole take, frames split into chunks across `threads` threads (0 =
// all). `clip` must hold the skeleton and be resized to targets.frames; its rotations and root
// translations are overwritten. Returns the per-frame fits; `information`, when given, receives
// per frame the joint_count() + 1 blocks of IkSolver::marginal_information (for the temporal solve).
// `warm_from_clip`: each frame starts from the clip's pose at that frame instead of the previous
// frame's solution (hinge angles are taken from the rotations).
std::vector<FrameFit> solve_frames(const JointTargets& targets, const std::vector<std::optional<Hinge>>& hinges,
                                   const IkOptions& options, int threads, Clip& clip,
                                   const std::function<void(int, int)>& progress = {},
                                   std::vector<Eigen::Matrix3d>* information = nullptr, bool warm_from_clip = false);

}  // namespace huecap
