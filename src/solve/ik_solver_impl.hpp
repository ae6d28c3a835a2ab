#pragma once
// IkSolver's insides (see include/huecap/solve/ik_solver.hpp): the skeleton's structure as flat
// arrays and the per-frame scratch space, allocated once in the constructor so solve() never
// allocates. Shared by ik_solver.cpp (Levenberg-Marquardt) and initial_pose.cpp (first guess).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "huecap/solve/ik_solver.hpp"

namespace huecap {

struct IkSolver::Impl {
    Impl(const Skeleton& skeleton, const std::vector<std::optional<Hinge>>& hinges, const std::vector<double>& weights,
         const IkOptions& options);

    FrameFit solve(const Eigen::Vector3d* targets, SkeletonPose& pose, const std::uint8_t* bridged,
                   const Eigen::Matrix3d* shapes);
    void forward(const SkeletonPose& pose);
    double cost(const Eigen::Vector3d* targets) const;
    void guess(const Eigen::Vector3d* targets, SkeletonPose& pose);
    void build_normal_equations(const Eigen::Vector3d* targets);
    void solve_normal_equations(double lambda);
    void apply_step(const SkeletonPose& from, SkeletonPose& to) const;

    int n_ = 0;
    IkOptions options_;
    std::vector<int> parent_;
    std::vector<Eigen::Vector3d> offset_;
    std::vector<char> hinge_;
    std::vector<Eigen::Vector3d> axis_;
    std::vector<double> min_angle_, max_angle_;
    std::vector<double> weight_;
    // Guess: per joint the nearest targeted descendants with a non-zero rest vector (CSR).
    std::vector<int> guide_begin_, guide_joint_;
    std::vector<Eigen::Vector3d> guide_rest_;
    std::vector<int> twist_hinge_;  // the hinge child that fixes this joint's twist, or -1
    // Normal equations: node 0 is the root translation, node j + 1 joint j's rotation; each node
    // lists its ancestor nodes from the top (CSR), and the off-diagonal blocks follow that list.
    std::vector<int> anc_begin_, anc_;
    int max_depth_ = 0;
    // Per-frame work space.
    std::vector<double> w_;                       // effective scalar weights this frame
    std::vector<Eigen::Matrix3d> W_;              // effective weight matrices w_ * S this frame
    bool isotropic_ = true;                       // no shapes given this frame: W_ = w_ I
    std::vector<Eigen::Vector3d> last_targets_;   // the targets of the frame last solved
    int solved_targets_ = 0;                      // and how many of them were seen
    std::vector<Eigen::Matrix3d> R_;              // world rotations
    std::vector<Eigen::Matrix3d> R_base_;         // world rotations of the pose a step starts from
    std::vector<Eigen::Vector3d> p_;              // world positions
    std::vector<Eigen::Vector3d> r_;              // residuals p - t
    // Strict-descendant moments per joint: sum W, sum W [p]x, sum [p]x W [p]x, sum p x W r, sum W r.
    std::vector<Eigen::Matrix3d> mT0_, mT1_, mT2_;
    std::vector<Eigen::Vector3d> mG1_, mG0_;
    std::vector<char> active_;                    // per node
    std::vector<Eigen::Matrix3d> Hd_, Hoff_, Hd0_, Hoff0_, Dinv_, L_;
    std::vector<Eigen::Vector3d> g_, g0_, delta_, hinge_world_axis_;
    SkeletonPose trial_;
    std::vector<Eigen::Vector3d> guide_u_, guide_r_;
    std::vector<double> guide_w_;
};

}  // namespace huecap
