#include "huecap/solve/motion_quality.hpp"

#include <cmath>
#include <limits>

namespace huecap {

std::vector<JointJitter> joint_jitter(const Clip& clip) {
    const int F = clip.frame_count(), n = clip.joint_count();
    std::vector<std::vector<Eigen::Vector3d>> p(F);
    for (int f = 0; f < F; ++f) p[f] = world_positions(clip, f);
    std::vector<JointJitter> out;
    for (int j = 0; j < n; ++j) {
        double sum = 0;
        for (int f = 1; f + 1 < F; ++f) sum += ((p[f + 1][j] - 2 * p[f][j] + p[f - 1][j]) * clip.rate * clip.rate).squaredNorm();
        out.push_back({clip.skeleton.joints[j].name, F > 2 ? std::sqrt(sum / (F - 2)) : 0.0});
    }
    return out;
}

std::vector<FootSlide> foot_slide(const Clip& clip, const FootContacts& c) {
    const int F = std::min(clip.frame_count(), c.frames);
    std::vector<std::vector<Eigen::Vector3d>> p(F);
    for (int f = 0; f < F; ++f) p[f] = world_positions(clip, f);
    auto speed = [&](int joint, int f) {
        const int f0 = std::max(0, f - 1), f1 = std::min(F - 1, f + 1);
        Eigen::Vector3d v = (p[f1][joint] - p[f0][joint]) * clip.rate / std::max(1, f1 - f0);
        v.y() = 0;
        return v.norm();
    };
    std::vector<FootSlide> out;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < c.feet.size(); ++k) {
        FootSlide s;
        s.foot = c.feet[k];
        double ankle = 0, toe = 0;
        for (int f = 0; f < F; ++f) {
            if (!c.in_stance(f, static_cast<int>(k))) continue;
            ++s.stance_frames;
            ankle += speed(c.ankle[k], f);
            if (c.toe[k] >= 0) toe += speed(c.toe[k], f);
        }
        s.ankle_speed = s.stance_frames ? ankle / s.stance_frames : nan;
        s.toe_speed = s.stance_frames && c.toe[k] >= 0 ? toe / s.stance_frames : nan;
        out.push_back(s);
    }
    return out;
}

}  // namespace huecap
