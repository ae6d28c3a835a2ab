// The per-frame IK over a take: each thread solves a contiguous chunk with its own solver,
// starting a few frames early so its warm start has settled when its own frames begin.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>

#include "huecap/error.hpp"
#include "huecap/solve/solve.hpp"

namespace huecap {

namespace {

constexpr int kRunIn = 16;  // frames solved before a chunk's first, to warm the solver up

void solve_chunk(const JointTargets& targets, const std::vector<std::optional<Hinge>>& hinges,
                 const IkOptions& options, int begin, int end, Clip& clip, std::vector<FrameFit>& fits,
                 std::vector<Eigen::Matrix3d>* information, bool warm_from_clip, std::atomic<int>& done) {
    IkSolver solver(clip.skeleton, hinges, targets.weights, options);
    const int n = targets.joints;
    SkeletonPose pose = SkeletonPose::rest(n);
    const int start = warm_from_clip ? begin : std::max(0, begin - kRunIn);
    const bool shaped = targets.shapes.size() == targets.positions.size();
    std::vector<Eigen::Matrix3d> blocks;
    for (int f = start; f < end; ++f) {
        const std::size_t row = static_cast<std::size_t>(f) * n;
        if (warm_from_clip) {
            pose.root_position = clip.translation(f, 0);
            for (int j = 0; j < n; ++j) {
                pose.rotations[j] = clip.rotation(f, j);
                if (hinges[j]) pose.hinge_angles[j] = hinge_angle(pose.rotations[j], hinges[j]->axis);
            }
        }
        const FrameFit fit = solver.solve(&targets.positions[row], pose,
                                          targets.bridged.size() == targets.positions.size() ? &targets.bridged[row] : nullptr,
                                          shaped ? &targets.shapes[row] : nullptr);
        if (f < begin) continue;
        if (information) {
            solver.marginal_information(blocks);
            std::copy(blocks.begin(), blocks.end(), information->begin() + static_cast<std::ptrdiff_t>(f) * (n + 1));
        }
        fits[f] = fit;
        clip.translation(f, 0) = pose.root_position;
        for (int j = 0; j < n; ++j) clip.rotation(f, j) = pose.rotations[j];
        if ((f & 255) == 0) done.fetch_add(256 > end - f ? end - f : 256, std::memory_order_relaxed);
    }
}

}  // namespace

std::vector<FrameFit> solve_frames(const JointTargets& targets, const std::vector<std::optional<Hinge>>& hinges,
                                   const IkOptions& options, int threads, Clip& clip,
                                   const std::function<void(int, int)>& progress,
                                   std::vector<Eigen::Matrix3d>* information, bool warm_from_clip) {
    if (clip.frame_count() != targets.frames || clip.joint_count() != targets.joints)
        throw Error("solve_frames: the clip must have the targets' frames and joints");
    std::vector<FrameFit> fits(targets.frames);
    if (information) information->assign(static_cast<std::size_t>(targets.frames) * (targets.joints + 1), Eigen::Matrix3d::Zero());
    if (targets.frames == 0) return fits;
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, std::max(1, targets.frames / (4 * kRunIn)));
    std::atomic<int> done{0};
    if (threads == 1) {
        solve_chunk(targets, hinges, options, 0, targets.frames, clip, fits, information, warm_from_clip, done);
    } else {
        std::vector<std::thread> pool;
        std::vector<std::exception_ptr> errors(threads);
        for (int t = 0; t < threads; ++t) {
            const int begin = static_cast<int>(static_cast<long long>(targets.frames) * t / threads);
            const int end = static_cast<int>(static_cast<long long>(targets.frames) * (t + 1) / threads);
            pool.emplace_back([&, t, begin, end] {
                try {
                    solve_chunk(targets, hinges, options, begin, end, clip, fits, information, warm_from_clip, done);
                } catch (...) {
                    errors[t] = std::current_exception();
                }
            });
        }
        for (auto& th : pool) th.join();
        for (auto& e : errors)
            if (e) std::rethrow_exception(e);
    }
    // Quaternions continuous across the whole take (chunks may start in the other hemisphere).
    for (int f = 1; f < targets.frames; ++f)
        for (int j = 0; j < targets.joints; ++j)
            clip.rotation(f, j) = same_hemisphere(clip.rotation(f, j), clip.rotation(f - 1, j));
    if (progress) progress(targets.frames, targets.frames);
    return fits;
}

}  // namespace huecap
