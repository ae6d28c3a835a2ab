#include "huecap/solve/gap_filling.hpp"

namespace huecap {

// Cubic Hermite between known samples at frames a and b (a < b), slopes per frame.
static void bridge(JointTargets& t, int joint, int a, int b) {
    const Eigen::Vector3d pa = t.at(a, joint), pb = t.at(b, joint);
    const double h = b - a;
    const Eigen::Vector3d chord = (pb - pa) / h;
    const Eigen::Vector3d ma = a > 0 && t.has(a - 1, joint) ? Eigen::Vector3d(pa - t.at(a - 1, joint)) : chord;
    const Eigen::Vector3d mb = b + 1 < t.frames && t.has(b + 1, joint) ? Eigen::Vector3d(t.at(b + 1, joint) - pb) : chord;
    for (int f = a + 1; f < b; ++f) {
        const double s = (f - a) / h, s2 = s * s, s3 = s2 * s;
        t.at(f, joint) = (2 * s3 - 3 * s2 + 1) * pa + (s3 - 2 * s2 + s) * h * ma +
                         (-2 * s3 + 3 * s2) * pb + (s3 - s2) * h * mb;
        t.bridged[static_cast<std::size_t>(f) * t.joints + joint] = 1;
    }
}

std::vector<TargetGap> fill_target_gaps(JointTargets& t, int max_gap_frames) {
    std::vector<TargetGap> gaps;
    if (t.bridged.size() != t.positions.size()) t.bridged.assign(t.positions.size(), 0);
    for (int j = 0; j < t.joints; ++j) {
        if (!t.targeted(j)) continue;
        int f = 0;
        while (f < t.frames) {
            if (t.has(f, j)) {
                ++f;
                continue;
            }
            TargetGap g;
            g.joint = j;
            g.first = f;
            while (f < t.frames && !t.has(f, j)) ++f;
            g.last = f - 1;
            const bool inside = g.first > 0 && g.last + 1 < t.frames;
            if (inside && g.length() <= max_gap_frames) {
                bridge(t, j, g.first - 1, g.last + 1);
                g.filled = true;
            }
            gaps.push_back(g);
        }
    }
    return gaps;
}

}  // namespace huecap
