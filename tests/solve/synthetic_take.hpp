#pragma once
// Synthetic takes for the solver tests: a template skeleton moved through smooth, varied poses
// (hinges within their range), its joint positions written as markers named after the joints;
// the noisy closed loop built on them (white noise on those markers, a marker set naming the
// joints, solve options for motion without a gait) and the joint error against the truth.
#include <cmath>
#include <random>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "huecap/solve/solve.hpp"

namespace huecap::test {

// Each joint rotates about a random fixed axis by a sinusoid of its own phase and amplitude;
// hinges bend between 5 and 95 degrees; the root walks forward.
inline Clip synthetic_clip(const SkeletonTemplate& t, int frames, double rate, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Clip clip;
    clip.skeleton = t.skeleton;
    clip.rate = rate;
    clip.resize(frames);
    const int n = clip.joint_count();
    std::vector<Eigen::Vector3d> axes(n);
    std::vector<double> amp(n), phase(n), freq(n);
    for (int j = 0; j < n; ++j) {
        axes[j] = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        amp[j] = 0.3 + 0.4 * std::abs(u(rng));
        phase[j] = 3 * u(rng);
        freq[j] = 0.5 + std::abs(u(rng));
    }
    for (int f = 0; f < frames; ++f) {
        const double time = f / rate;
        clip.translation(f, 0) = t.skeleton.joints[0].offset + Eigen::Vector3d(0.1 * std::sin(time), 0.02 * std::sin(5 * time), 0.8 * time);
        for (int j = 0; j < n; ++j) {
            const double s = std::sin(2 * M_PI * freq[j] * time + phase[j]);
            if (t.hinges[j]) {
                const double deg = 50 + 45 * s;
                clip.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, t.hinges[j]->axis));
            } else {
                clip.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(amp[j] * s, axes[j]));
            }
        }
    }
    return clip;
}

inline MarkerSequence joints_as_markers(const Clip& clip) {
    MarkerSequence m;
    for (const auto& j : clip.skeleton.joints) m.names.push_back(j.name);
    m.rate = clip.rate;
    m.first_frame = clip.first_frame;
    m.resize(clip.frame_count());
    for (int f = 0; f < clip.frame_count(); ++f) {
        const auto p = world_positions(clip, f);
        for (int j = 0; j < clip.joint_count(); ++j) m.at(f, j) = p[j].cast<float>();
    }
    m.source_format = "capture";
    m.source_units = "m";
    m.source_up_axis = "Y";
    return m;
}

// White noise of `sigma_m` per coordinate on every sample, seeded.
inline void add_white_noise(MarkerSequence& markers, double sigma_m, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma_m));
    for (auto& p : markers.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
}

// A closed loop: `truth` (synthetic_clip of the template) and its joints as markers, with noise
// added by the caller; `set` names one marker per joint.
struct ClosedLoopTake {
    Clip truth;
    MarkerSequence markers;
    MarkerSet set;
};

// synthetic_clip(t, frames, rate, seed) with white noise of `sigma_m` (seeded by `noise_seed`).
inline ClosedLoopTake noisy_closed_loop(const SkeletonTemplate& subject, const Skeleton& solved_skeleton, int frames,
                                        double rate, unsigned seed, double sigma_m, unsigned noise_seed) {
    ClosedLoopTake take;
    take.truth = synthetic_clip(subject, frames, rate, seed);
    take.markers = joints_as_markers(take.truth);
    if (sigma_m > 0) add_white_noise(take.markers, sigma_m, noise_seed);
    take.set = marker_set_from_joint_names(solved_skeleton, take.markers.names);
    return take;
}

// Solve options for the random joint motion of synthetic_clip: no gait, so no feet to plant.
inline SolveOptions random_motion_options() {
    SolveOptions o;
    o.contacts.mode = ContactOptions::Mode::off;
    return o;
}

// RMS distance (mm) of every joint of `solved` from the same joint of `truth`, over all frames.
inline double joint_rms_mm(const Clip& truth, const Clip& solved) {
    double sq = 0;
    long n = 0;
    for (int f = 0; f < truth.frame_count(); ++f) {
        const auto p = world_positions(truth, f), q = world_positions(solved, f);
        for (std::size_t j = 0; j < p.size(); ++j) sq += (p[j] - q[j]).squaredNorm(), ++n;
    }
    return n ? 1000 * std::sqrt(sq / n) : 0.0;
}

}  // namespace huecap::test
