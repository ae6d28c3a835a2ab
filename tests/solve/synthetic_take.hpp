#pragma once
// Synthetic takes for the solver tests: a template skeleton moved through smooth, varied poses
// (hinges within their range), its joint positions written as markers named after the joints.
#include <cmath>
#include <random>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/solve/skeleton_template.hpp"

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

}  // namespace huecap::test
