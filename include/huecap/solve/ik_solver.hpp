#pragma once
// Per-frame inverse kinematics: the pose of a skeleton (root translation and every joint's local
// rotation) that brings its joints onto their targets.
//
// Cost minimised in each frame:
//
//     E(x, q) = sum_j  w_j * (p_j(x, q) - t_j)^T S_j (p_j(x, q) - t_j)
//
// over the root position x and the local rotations q of all joints, where p_j is joint j's world
// position by forward kinematics, t_j its target (from the marker set), w_j the marker set's
// weight for j, or 0 when the target is missing in this frame (NaN markers drop out), and S_j
// the target's inverse covariance relative to the take's reference (identity unless the caller
// gives shapes: a stereo point is far less sure along its depth than across it). Hinge
// joints (knees, elbows) rotate only about their axis, within their range (the only joint
// limits); a joint with no target below it keeps its warm-start rotation.
//
// Method: an analytic first guess, then Levenberg-Marquardt.
//  - Guess, root to leaves: each joint's rotation maps its rest vectors to the nearest targeted
//    descendants onto the observed ones (weighted Kabsch/SVD with two or more, e.g. the pelvis
//    from both hips and the spine; the shortest swing from the warm start with one). A joint
//    whose single child is a hinge is twisted so the hinge axis is normal to the plane of the
//    three joints (hip-knee-ankle, shoulder-elbow-wrist) when the limb is bent by more than 6 deg.
//    A hinge takes the angle that best aligns its rest vectors about its axis.
//  - LM on world-frame rotation increments d_k at every joint and the root translation: with
//    a = p_i - p_k the Jacobian of p_i is -[a]x for each descendant i of k, so J^T W J and J^T W r
//    follow in closed form from per-subtree weighted moments (sum W, sum W [p]x, sum [p]x W [p]x,
//    sum p x W r, sum W r, with W = w S). The normal equations have the tree's sparsity (joint k couples only
//    with its ancestors); they are solved by block elimination from the leaves up, O(joints *
//    depth^2) 3x3 products, with no allocation. Marquardt damping lambda * trace(H_kk)/3 on each
//    block keeps the solution unique where the targets leave rotations free (bone twist with one
//    child), so those stay at the warm start.
//  - The previous frame's pose is the warm start; quaternions are kept in its hemisphere.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "huecap/skeleton.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct SkeletonPose {
    Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
    std::vector<Eigen::Quaterniond> rotations;  // local to the parent, one per joint
    std::vector<double> hinge_angles;           // radians; used for hinge joints only

    // The rest pose of `joints` joints at the origin.
    static SkeletonPose rest(int joints);
};

struct IkOptions {
    bool analytic_guess = true;
    int max_iterations = 8;
    double step_tolerance = 1e-7;      // stop when no increment exceeds this (radians, metres)
    double initial_damping = 1e-4;     // lambda relative to each block's trace
    double cost_tolerance = 1e-14;     // stop when the cost (m^2) falls below this
    double relative_decrease = 1e-3;   // stop when an iteration lowers the cost by less than this part
    // A target bridged across a marker gap is a guess: it only steers what the measured targets
    // leave free (with hip and ankle seen and the bone lengths fixed, the knee's bend is set;
    // an interpolated knee only says which way it points).
    double bridged_weight = 0.1;
};

struct FrameFit {
    double cost = 0.0;      // E at the solution, m^2 (weighted)
    int targets = 0;        // targets seen this frame
    int iterations = 0;     // LM iterations taken
};

class IkSolver {
public:
    // `weights`: per joint, the weight of its target (0 for joints without one). Throws Error
    // when sizes disagree or no weight is positive.
    IkSolver(const Skeleton& skeleton, const std::vector<std::optional<Hinge>>& hinges,
             const std::vector<double>& weights, const IkOptions& options = {});
    ~IkSolver();
    IkSolver(IkSolver&&) noexcept;
    IkSolver& operator=(IkSolver&&) noexcept;

    // Solves one frame. `targets` holds joint_count() positions (NaN = missing); `bridged`, when
    // given, flags per joint the targets interpolated across a gap (weighed by bridged_weight);
    // `shapes`, when given, holds per joint a 3x3 weight matrix (the inverse of the target's
    // covariance relative to the take's reference variance; identity = isotropic), which turns
    // the squared distances of E into Mahalanobis ones: r^T w_j S_j r. `pose` is the warm start
    // on entry and the solution on return. No allocation.
    FrameFit solve(const Eigen::Vector3d* targets, SkeletonPose& pose, const std::uint8_t* bridged = nullptr,
                   const Eigen::Matrix3d* shapes = nullptr);

    // The Gauss-Newton information of the pose last solved, per node (0: root translation,
    // j + 1: joint j's rotation as a world-frame increment): the diagonal blocks of J^T W J, in
    // the weights' units per m^2 (translation) or per rad^2 (rotation). Zero where nothing
    // constrains the node. Used by the temporal solve to weigh each frame's pose.
    void information(std::vector<Eigen::Matrix3d>& per_node) const;
    // The same blocks, but a hinge's information with every other node free (the inverse of its
    // entry of the inverse of J^T W J, about its axis): a knee whose own target is missing is
    // hardly fixed by the ankle when the leg is nearly straight, however sure it looks with the
    // hip held still. What the temporal solve weighs each frame by. Allocates.
    void marginal_information(std::vector<Eigen::Matrix3d>& per_node) const;

    // World joint positions of the pose last solved.
    const std::vector<Eigen::Vector3d>& positions() const;
    // World rotations of the pose last solved.
    const std::vector<Eigen::Matrix3d>& world_rotations() const;
    int joint_count() const;

private:
    struct Impl;  // the solver's structure and scratch space (src/solve/ik_solver_impl.hpp)
    std::unique_ptr<Impl> impl_;
};

}  // namespace huecap
