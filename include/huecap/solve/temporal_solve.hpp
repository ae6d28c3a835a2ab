#pragma once
// The temporal solve: the per-frame IK poses of a take smoothed together in joint space, each
// frame weighed by how sure its IK pose is, against a prior that joints do not change their
// acceleration (or velocity) abruptly.
//
// Per node (the root translation, every joint's rotation; a hinge's angle), over all frames f:
//
//     min over d  sum_f  d_f^T H_f d_f / s^2  +  h sum_f |Delta^p (x + d)_f|^2 / (a dt^p)^2
//
// where x_f is the per-frame IK value (a rotation is corrected as exp(d_f) q_f in the parent's
// frame, and its finite differences are taken on the relative rotations log(q_{f+1} q_f^-1)),
// H_f the IK's Gauss-Newton information for the node at frame f (IkSolver::marginal_information:
// from the targets below the node, their weights and covariances, with the other nodes free), s the targets' reference noise
// (metres per coordinate, from the rig or estimated from the take), Delta^p the p-th difference
// across frames and a the prior's spread of the p-th derivative (rad/s^p for rotations, m/s^p for
// the root), h the node's mean information over the take. Weighing the prior by h gives every
// node the cut-off a lone target of noise s would get (the IK's information of one node is
// conditional on the others held still, so on its own it would make the nodes near the root,
// which many targets constrain, look far surer than they are). The cost is quadratic in d: one block-banded system per node, solved by a banded
// Cholesky factorisation in O(frames), a few passes re-linearising the rotations.
//
// So the prior is weak where the measurements are sure (many, close, low-noise targets) and
// strong where they are not; noisier markers get more smoothing, and a rapid swing that the
// markers clearly show is kept (the prior on the p-th derivative leaves polynomials of lower
// degree untouched).
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/solve/ik_solver.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct TemporalOptions {
    bool enabled = true;             // false: the per-frame IK alone
    int order = 3;                   // p: 2 penalises acceleration, 3 penalises jerk
    double spread = 1000.0;          // a: the prior's spread of the targets' p-th derivative, m/s^p
    double noise_m = 0.0;            // s: reference target noise per coordinate; 0 = estimated
    int passes = 2;                  // re-linearisations of the rotations
    bool smooth_targets = true;      // smooth each target's track first (weighed by its covariance)
    int rounds = 1;                  // more: solve every frame again from its smoothed pose, smooth again
    // Every frame's information gets this share of the node's mean in every direction: what a
    // frame's targets leave free (a twist with one target below, a joint whose targets vanish
    // at the end of the take) stays near the per-frame pose instead of following the prior's
    // polynomial out of the measured span.
    double information_floor = 0.01;
};

// Noise per coordinate of the measured (not bridged) targets, estimated from their third
// differences across frames (white noise: 20 s^2 per coordinate), by the median so that fast
// motion and swaps weigh little. 0 when fewer than 8 differences exist.
double estimate_target_noise(const JointTargets& targets);

// Smooths `clip` in place. `information`: frame-major, joint_count() + 1 blocks per frame, as
// IkSolver::marginal_information gives them; `noise_m` the reference noise s (> 0). Hinge rotations stay
// about their axes and within their ranges. Throws Error when sizes disagree.
void smooth_in_joint_space(Clip& clip, const std::vector<std::optional<Hinge>>& hinges,
                           const std::vector<Eigen::Matrix3d>& information, double noise_m,
                           const TemporalOptions& options);

// Each target's track smoothed by the same prior, its samples weighed by their shapes (a stereo
// point is smoothed more along its depth than across it); bridged samples weigh 0.1, missing ones
// nothing and stay missing.
void smooth_targets(JointTargets& targets, double noise_m, const TemporalOptions& options);

// The whole temporal solve of a take whose per-frame IK `clip` and `information` hold: smooths,
// then solves every frame again from its smoothed pose (so the split of each pose between
// joints that the markers leave free, such as a bone's twist against its child's rotation, runs
// smoothly through the take instead of jumping where the per-frame solve jumped), and smooths
// that. `information` is overwritten; `fitted`, when given, receives the targets the last
// per-frame solve fitted (smoothed when smooth_targets is on).
void temporal_solve(const JointTargets& targets, const std::vector<std::optional<Hinge>>& hinges, const IkOptions& ik,
                    int threads, double noise_m, const TemporalOptions& options, Clip& clip,
                    std::vector<Eigen::Matrix3d>& information, JointTargets* fitted = nullptr);

}  // namespace huecap
