// The per-frame IK: exact targets are reached, noisy ones give a local minimum of the documented
// cost, missing targets drop out, hinges stay hinges.
#include <gtest/gtest.h>

#include <random>

#include "huecap/solve/ik_solver.hpp"
#include "huecap/solve/solve.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

const SkeletonTemplate& paper15() {
    static const SkeletonTemplate t = find_skeleton_template("paper15");
    return t;
}

std::vector<Eigen::Vector3d> targets_of(const Clip& clip, int frame) { return world_positions(clip, frame); }

double cost_of(const Skeleton& s, const SkeletonPose& pose, const std::vector<Eigen::Vector3d>& t) {
    Clip c;
    c.skeleton = s;
    c.resize(1);
    c.translation(0, 0) = pose.root_position;
    for (int j = 0; j < c.joint_count(); ++j) c.rotation(0, j) = pose.rotations[j];
    const auto p = world_positions(c, 0);
    double e = 0;
    for (std::size_t j = 0; j < p.size(); ++j)
        if (t[j].allFinite()) e += (p[j] - t[j]).squaredNorm();
    return e;
}

}  // namespace

TEST(IkSolver, ReachesExactTargetsOfVariedPoses) {
    const auto& t = paper15();
    const Clip truth = test::synthetic_clip(t, 120, 60, 7);
    IkSolver solver(t.skeleton, t.hinges, std::vector<double>(t.skeleton.joint_count(), 1.0));
    SkeletonPose pose = SkeletonPose::rest(t.skeleton.joint_count());
    double worst = 0;
    for (int f = 0; f < truth.frame_count(); ++f) {
        const auto target = targets_of(truth, f);
        solver.solve(target.data(), pose);
        for (int j = 0; j < t.skeleton.joint_count(); ++j)
            worst = std::max(worst, (solver.positions()[j] - target[j]).norm());
    }
    EXPECT_LT(worst, 1e-6);
}

TEST(IkSolver, AnalyticGuessAloneIsCloseAndLmFinishesFromRest) {
    const auto& t = paper15();
    const Clip truth = test::synthetic_clip(t, 30, 30, 11);
    IkOptions guess_only;
    guess_only.max_iterations = 0;
    IkOptions lm_only;
    lm_only.analytic_guess = false;
    lm_only.max_iterations = 60;
    const std::vector<double> w(t.skeleton.joint_count(), 1.0);
    IkSolver a(t.skeleton, t.hinges, w, guess_only), b(t.skeleton, t.hinges, w, lm_only);
    SkeletonPose pa = SkeletonPose::rest(t.skeleton.joint_count()), pb = pa;
    for (int f = 0; f < truth.frame_count(); ++f) {
        const auto target = targets_of(truth, f);
        a.solve(target.data(), pa);
        b.solve(target.data(), pb);
        for (int j = 0; j < t.skeleton.joint_count(); ++j) {
            EXPECT_LT((a.positions()[j] - target[j]).norm(), 5e-3) << "guess, frame " << f << " joint " << j;
            EXPECT_LT((b.positions()[j] - target[j]).norm(), 1e-4) << "LM, frame " << f << " joint " << j;
        }
    }
}

TEST(IkSolver, NoisyTargetsGiveALocalMinimumOfTheCost) {
    const auto& t = paper15();
    const Clip truth = test::synthetic_clip(t, 5, 30, 3);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.01);
    IkSolver solver(t.skeleton, t.hinges, std::vector<double>(t.skeleton.joint_count(), 1.0));
    SkeletonPose pose = SkeletonPose::rest(t.skeleton.joint_count());
    for (int f = 0; f < truth.frame_count(); ++f) {
        auto target = targets_of(truth, f);
        for (auto& p : target) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        const FrameFit fit = solver.solve(target.data(), pose);
        const double e = cost_of(t.skeleton, pose, target);
        EXPECT_NEAR(fit.cost, e, 1e-12);
        EXPECT_GT(e, 0);
        // No small change of any free parameter lowers the cost.
        std::uniform_real_distribution<double> u(-1, 1);
        for (int trial = 0; trial < 200; ++trial) {
            SkeletonPose q = pose;
            q.root_position += 1e-4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
            for (int j = 0; j < t.skeleton.joint_count(); ++j) {
                if (t.hinges[j]) {
                    q.rotations[j] = q.rotations[j] * Eigen::Quaterniond(Eigen::AngleAxisd(1e-4 * u(rng), t.hinges[j]->axis));
                } else {
                    const Eigen::Vector3d w = 1e-4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
                    q.rotations[j] = (q.rotations[j] * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
                }
            }
            EXPECT_GE(cost_of(t.skeleton, q, target), e * (1 - 1e-9));
        }
    }
}

TEST(IkSolver, MissingTargetsDropOutAndHingesStayHinges) {
    const auto& t = paper15();
    const Clip truth = test::synthetic_clip(t, 40, 30, 9);
    IkSolver solver(t.skeleton, t.hinges, std::vector<double>(t.skeleton.joint_count(), 1.0));
    SkeletonPose pose = SkeletonPose::rest(t.skeleton.joint_count());
    const int knee = t.skeleton.find("l_knee"), elbow = t.skeleton.find("r_elbow");
    for (int f = 0; f < truth.frame_count(); ++f) {
        auto target = targets_of(truth, f);
        target[knee] = Eigen::Vector3d::Constant(std::nan(""));  // the knee marker is lost
        const FrameFit fit = solver.solve(target.data(), pose);
        EXPECT_EQ(fit.targets, t.skeleton.joint_count() - 1);
        for (int j = 0; j < t.skeleton.joint_count(); ++j)
            if (j != knee) {
                EXPECT_LT((solver.positions()[j] - target[j]).norm(), 1e-3) << "frame " << f << " joint " << j;
            }
        for (int h : {knee, elbow}) {
            const Eigen::AngleAxisd aa(pose.rotations[h]);
            if (aa.angle() > 1e-6) {
                EXPECT_GT(std::abs(aa.axis().dot(t.hinges[h]->axis)), 1 - 1e-9);
            }
        }
    }
}

TEST(IkSolver, ThreadsSolveTheSameTake) {
    const auto& t = paper15();
    const Clip truth = test::synthetic_clip(t, 400, 60, 21);
    JointTargets targets;
    targets.frames = truth.frame_count();
    targets.joints = truth.joint_count();
    targets.rate = truth.rate;
    targets.weights.assign(targets.joints, 1.0);
    targets.sources.assign(targets.joints, "");
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0.0, 0.003);
    for (int f = 0; f < truth.frame_count(); ++f)
        for (const auto& p : world_positions(truth, f))
            targets.positions.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    Clip one, four;
    one.skeleton = four.skeleton = t.skeleton;
    one.resize(targets.frames);
    four.resize(targets.frames);
    const auto fits1 = solve_frames(targets, t.hinges, IkOptions{}, 1, one);
    const auto fits4 = solve_frames(targets, t.hinges, IkOptions{}, 4, four);
    double worst = 0;
    for (int f = 0; f < targets.frames; ++f) {
        EXPECT_NEAR(fits1[f].cost, fits4[f].cost, 1e-9);
        const auto a = world_positions(one, f), b = world_positions(four, f);
        for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, (a[j] - b[j]).norm());
        for (int j = 0; f > 0 && j < targets.joints; ++j)  // quaternions continuous through chunk seams
            EXPECT_GE(four.rotation(f, j).dot(four.rotation(f - 1, j)), 0.0);
    }
    EXPECT_LT(worst, 1e-5);
}
