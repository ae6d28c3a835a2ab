// Solver speed: frames per second of the per-frame IK (guess + Levenberg-Marquardt) for the
// 31-joint CMU skeleton (closed loop on cmu_131_01.bvh, exact and with 5 mm noise) and for the
// cmu41 marker set on real data (cmu_85_02.c3d), single thread and all threads; beside them the
// rate of the whole temporal solve (per-frame IK with information, smoothing, per-frame IK again).
// Usage: huecap_bench_solve [DATA_DIR]   (default $HUECAP_DATA or ../shared/data)
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>

#include "huecap/io/read.hpp"
#include "huecap/io/units.hpp"
#include "huecap/solve/calibration.hpp"
#include "huecap/solve/gap_filling.hpp"
#include "huecap/solve/solve.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

MarkerSequence joints_as_markers(const Clip& clip) {
    MarkerSequence m;
    for (const auto& j : clip.skeleton.joints) m.names.push_back(j.name);
    m.rate = clip.rate;
    m.resize(clip.frame_count());
    for (int f = 0; f < clip.frame_count(); ++f) {
        const auto p = world_positions(clip, f);
        for (int j = 0; j < clip.joint_count(); ++j) m.at(f, j) = p[j].cast<float>();
    }
    return m;
}

double cpu_seconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Speed {
    double temporal_cpu_fps = 0;  // the temporal solve after the per-frame IK, this thread
    double wall_fps = 0;  // frames per second of wall time
    double cpu_fps = 0;   // frames per second of CPU time (this thread / the process): the figure
                          // that does not depend on what else the machine runs
    double iterations = 0;
};

// Runs solve_frames over the take until at least a second has passed.
Speed measure(const JointTargets& targets, const SkeletonTemplate& t, int threads) {
    Clip clip;
    clip.skeleton = t.skeleton;
    clip.resize(targets.frames);
    long frames = 0, its = 0;
    const clockid_t clock = threads == 1 ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID;
    const double cpu0 = cpu_seconds(clock);
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    do {
        const auto fits = solve_frames(targets, t.hinges, IkOptions{}, threads, clip);
        for (const auto& f : fits) its += f.iterations;
        frames += targets.frames;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < 1.0);
    Speed s;
    s.wall_fps = frames / elapsed;
    s.cpu_fps = frames / (cpu_seconds(clock) - cpu0);
    s.iterations = static_cast<double>(its) / frames;
    if (threads == 1) {
        // The temporal solve: the per-frame IK with its information, then smoothing and a second IK.
        const double noise = estimate_target_noise(targets);
        std::vector<Eigen::Matrix3d> information;
        long tframes = 0;
        const double t0 = cpu_seconds(clock);
        const auto tstart = std::chrono::steady_clock::now();
        do {
            solve_frames(targets, t.hinges, IkOptions{}, 1, clip, {}, &information);
            temporal_solve(targets, t.hinges, IkOptions{}, 1, noise > 0 ? noise : 1e-3, TemporalOptions{}, clip, information);
            tframes += targets.frames;
        } while (std::chrono::duration<double>(std::chrono::steady_clock::now() - tstart).count() < 1.0);
        s.temporal_cpu_fps = tframes / (cpu_seconds(clock) - t0);
    }
    return s;
}

void report(const char* what, const JointTargets& targets, const SkeletonTemplate& t) {
    const Speed one = measure(targets, t, 1);
    const Speed all = measure(targets, t, 0);
    std::printf("%-40s %2d joints | 1 thread: %7.0f frames/s wall, %7.0f per CPU-second | %u threads: %7.0f frames/s wall"
                " | %.2f LM iterations/frame | temporal solve, 1 thread: %7.0f per CPU-second\n",
                what, t.skeleton.joint_count(), one.wall_fps, one.cpu_fps,
                std::max(1u, std::thread::hardware_concurrency()), all.wall_fps, one.iterations, one.temporal_cpu_fps);
}

JointTargets prepared(const MarkerSequence& markers, const MarkerSet& set, SkeletonTemplate& t) {
    const MarkerBinding b = bind_marker_set(set, t.skeleton, markers.names);
    JointTargets targets = compute_joint_targets(b, markers, t.skeleton.joint_count());
    fill_target_gaps(targets, static_cast<int>(0.5 * markers.rate));
    t.skeleton = calibrate_bone_lengths(t.skeleton, targets).skeleton;
    return targets;
}

}  // namespace

int main(int argc, char** argv) {
    fs::path data = argc > 1 ? fs::path(argv[1])
                   : std::getenv("HUECAP_DATA") ? fs::path(std::getenv("HUECAP_DATA"))
                                                : fs::path(HUECAP_SOURCE_DIR) / ".." / "shared" / "data";
    try {
        const Clip cmu = read_motion(data / "bvh/cmu_131_01.bvh", MotionReadOptions{*metres_per_unit("cmu")});
        MarkerSequence exact = joints_as_markers(cmu);
        SkeletonTemplate t = template_from_skeleton(cmu.skeleton, "cmu_131_01");
        const MarkerSet by_name = marker_set_from_joint_names(cmu.skeleton, exact.names);
        std::printf("load average now: see uptime; wall-clock figures fall when other work shares the cores\n");
        report("CMU 131_01 closed loop, exact joints", prepared(exact, by_name, t), t);
        MarkerSequence noisy = exact;
        std::mt19937 rng(1);
        std::normal_distribution<float> noise(0.0f, 0.005f);
        for (auto& p : noisy.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
        SkeletonTemplate tn = template_from_skeleton(cmu.skeleton, "cmu_131_01");
        report("CMU 131_01 closed loop, 5 mm noise", prepared(noisy, by_name, tn), tn);
    } catch (const std::exception& e) {
        std::printf("CMU 131_01: skipped (%s)\n", e.what());
    }
    try {
        const MarkerSequence real = read_markers(data / "c3d/cmu_85_02.c3d");
        const MarkerSet set = find_marker_set("cmu41");
        SkeletonTemplate t = find_skeleton_template(set.default_skeleton);
        report("cmu41 on cmu_85_02.c3d (real markers)", prepared(real, set, t), t);
    } catch (const std::exception& e) {
        std::printf("cmu41: skipped (%s)\n", e.what());
    }
    return 0;
}
