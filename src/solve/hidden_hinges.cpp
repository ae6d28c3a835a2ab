// A hidden limb's bend from continuity and the limb's triangle (see hidden_hinges.hpp).
#include "huecap/solve/hidden_hinges.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace huecap {

namespace {

// The angle from a to b about `axis`, both projected onto the plane normal to it.
double angle_about(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& axis) {
    const Eigen::Vector3d pa = a - a.dot(axis) * axis, pb = b - b.dot(axis) * axis;
    return std::atan2(pa.cross(pb).dot(axis), pa.dot(pb));
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

constexpr double kGridStep = 0.25 * M_PI / 180;  // the posterior's grid over a hinge's range

}  // namespace

int place_hidden_hinges(JointTargets& t, const Clip& clip, const std::vector<std::optional<Hinge>>& hinges,
                        const HiddenHingeOptions& o) {
    if (!o.enabled || !(clip.rate > 0) || t.frames != clip.frame_count() || t.frames < 2) return 0;
    const Skeleton& sk = clip.skeleton;
    const int F = t.frames, n = sk.joint_count();
    if (t.bridged.size() != t.positions.size()) t.bridged.assign(t.positions.size(), 0);
    const bool shaped = t.shapes.size() == t.positions.size();
    std::vector<std::vector<Eigen::Isometry3d>> world(F);
    for (int f = 0; f < F; ++f) world_transforms(clip, f, world[f]);
    const double drift = o.bend_drift_deg * M_PI / 180.0;
    auto measured = [&](int f, int k) { return t.has(f, k) && !t.bridged[static_cast<std::size_t>(f) * t.joints + k]; };
    auto set_target = [&](int f, int k, const Eigen::Vector3d& p) {
        const std::size_t i = static_cast<std::size_t>(f) * t.joints + k;
        t.positions[i] = p;
        t.bridged[i] = 0;  // no longer a guess across a gap: the next solve follows it
        if (shaped) t.shapes[i].setIdentity();
    };
    int placed = 0;
    for (int j = 1; j < n && j < static_cast<int>(hinges.size()); ++j) {
        // The limb: parent (hip), hinge (knee), child (ankle), all targeted.
        const int p = sk.joints[j].parent;
        if (!hinges[j] || !t.targeted(j) || p < 0 || !t.targeted(p)) continue;
        int c = -1;
        for (int k = j + 1; k < n && c < 0; ++k)
            if (sk.joints[k].parent == j && t.targeted(k)) c = k;
        if (c < 0) continue;
        const Hinge& h = *hinges[j];
        const double L1 = sk.joints[j].offset.norm(), L2 = sk.joints[c].offset.norm();  // bone lengths
        if (!(L1 > 0) || !(L2 > 0)) continue;
        // The segments' angle about the axis at hinge angle 0.
        const double gamma = angle_about(sk.joints[j].offset, sk.joints[c].offset, h.axis);
        const double lo = h.min_degrees * M_PI / 180, hi = h.max_degrees * M_PI / 180;
        std::vector<double> phi(F);
        for (int f = 0; f < F; ++f) phi[f] = hinge_angle(clip.rotation(f, j), h.axis);
        // The bend is known where the hinge and its child are measured and the parent has a
        // target (a hip bridged across a gap rides on the pelvis and stays good).
        auto known = [&](int f) { return t.has(f, p) && measured(f, j) && measured(f, c); };
        auto span_at = [&](double psi) { return std::sqrt(L1 * L1 + L2 * L2 + 2 * L1 * L2 * std::cos(psi)); };
        // How the hip-ankle distance misses the one the solved bend gives where all three are
        // seen: its bias (the bone lengths against the markers) and its noise, robustly.
        std::vector<double> miss;
        for (int f = 0; f < F; ++f)
            if (known(f)) miss.push_back((t.at(f, c) - t.at(f, p)).norm() - span_at(gamma + phi[f]));
        if (miss.empty()) continue;
        const double bias = median(miss);
        for (double& m : miss) m = std::abs(m - bias);
        // Twice their robust spread: the misses of a fit understate the noise of what it fitted.
        const double distance_sd = std::max(2 * 1.4826 * median(miss), o.distance_noise_floor_m);

        for (int f = 0; f < F;) {
            if (known(f)) {
                ++f;
                continue;
            }
            const int a = f - 1;  // last frame with a known bend before the run, -1 at the start
            while (f < F && !known(f)) ++f;
            const int b = f < F ? f : -1;  // first one after it, -1 at the end
            auto slope = [&](int k, int towards) {  // per frame, from the known neighbour
                const int m = k + towards;
                return m >= 0 && m < F && known(m) ? (phi[k] - phi[m]) * -towards : 0.0;
            };
            for (int i = a + 1; i < (b < 0 ? F : b); ++i) {
                if (!t.has(i, p)) continue;
                // Continuity: Hermite between the bends either side, or held at the take's ends.
                double guess, tau;
                if (a >= 0 && b >= 0) {
                    const double len = b - a, s = (i - a) / len, s2 = s * s, s3 = s2 * s;
                    guess = (2 * s3 - 3 * s2 + 1) * phi[a] + (s3 - 2 * s2 + s) * len * slope(a, -1) +
                            (-2 * s3 + 3 * s2) * phi[b] + (s3 - s2) * len * slope(b, 1);
                    tau = (i - a) * double(b - i) / len / clip.rate;
                } else {
                    const int edge = a >= 0 ? a : b;
                    guess = phi[edge];
                    tau = std::abs(i - edge) / clip.rate;
                }
                double bend = guess;
                // The triangle, where the ankle is measured and the knee hidden.
                const Eigen::Vector3d hip = t.at(i, p);
                if (measured(i, c)) {
                    const double d = (t.at(i, c) - hip).norm() - bias, sd = distance_sd;
                    const bool possible = d < L1 + L2 + 3 * sd && d > std::abs(L1 - L2) - 3 * sd;
                    if (possible) {
                        // The posterior mean of the bend on a grid over the hinge's range: the
                        // Gaussian guess times the likelihood of the distance (a Gaussian in d,
                        // far from one in the bend near straight, where d hardly moves).
                        const double sg = std::max(drift * tau, 1e-3);
                        double sum = 0, weight = 0;
                        for (double b = lo; b <= hi; b += kGridStep) {
                            const double e = (b - guess) / sg, r = (d - span_at(gamma + b)) / sd;
                            const double w = std::exp(-0.5 * (e * e + r * r));
                            sum += w * b, weight += w;
                        }
                        if (weight > 0) bend = sum / weight;
                    }
                }
                bend = std::clamp(bend, lo, hi);
                const double psi = gamma + bend;
                // Place the hidden targets where that bend puts them, in the plane normal to the
                // hinge's axis (from the solved pose), at the learned bone lengths.
                const Eigen::Vector3d axis = (world[i][j].linear() * h.axis).normalized();
                auto in_plane = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(axis) * axis); };
                Eigen::Vector3d upper_dir;
                if (measured(i, j)) {
                    upper_dir = t.at(i, j) - hip;
                } else if (measured(i, c)) {
                    // L1 w + L2 R(psi) w = |M| R(beta) w: the thigh is the span turned back by beta.
                    const Eigen::Vector3d span = t.at(i, c) - hip;
                    const double beta = std::atan2(L2 * std::sin(psi), L1 + L2 * std::cos(psi));
                    const Eigen::Vector3d w = in_plane(span);
                    if (w.norm() < 1e-9) continue;
                    upper_dir = Eigen::AngleAxisd(-beta, axis) * w.normalized();
                    upper_dir += span.dot(axis) / (L1 + L2) * axis;  // the span's tilt out of the plane, shared
                } else {
                    upper_dir = world[i][j].translation() - world[i][p].translation();
                }
                if (upper_dir.norm() < 1e-9) continue;
                upper_dir.normalize();
                if (!measured(i, j)) set_target(i, j, hip + L1 * upper_dir);
                if (!measured(i, c)) {
                    Eigen::Vector3d w = in_plane(upper_dir);
                    if (w.norm() < 1e-9) continue;
                    set_target(i, c, t.at(i, j) + L2 * (Eigen::AngleAxisd(psi, axis) * w.normalized()));
                }
                ++placed;
            }
        }
    }
    return placed;
}

}  // namespace huecap
