// The temporal solve (see temporal_solve.hpp): per node, a block-banded least-squares problem in
// the corrections to the per-frame IK trajectory, solved by banded Cholesky.
#include "huecap/solve/temporal_solve.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"
#include "huecap/solve/solve.hpp"

namespace huecap {

namespace {

constexpr int kMaxOrder = 3;

Eigen::Vector3d log_map(const Eigen::Quaterniond& q) {
    const Eigen::Quaterniond u = q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
    const double s = u.vec().norm();
    if (s < 1e-12) return 2.0 * u.vec();
    return u.vec() * (2.0 * std::atan2(s, u.w()) / s);
}

Eigen::Quaterniond exp_map(const Eigen::Vector3d& v) {
    const double angle = v.norm();
    if (angle < 1e-12) return Eigen::Quaterniond(1, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

// (-1)^(p-i) binomial(p, i): the p-th difference.
std::array<double, kMaxOrder + 1> difference_coefficients(int p) {
    std::array<double, kMaxOrder + 1> c{};
    c[0] = 1;
    for (int k = 0; k < p; ++k) {  // multiply by (z - 1)
        for (int i = k + 1; i > 0; --i) c[i] = c[i - 1] - c[i];
        c[0] = -c[0];
    }
    return c;
}

// One node's problem: minimise sum_f (d_f + acc_f)^T (H_f + floor I) (d_f + acc_f) + lambda sum_s |a_s + sum_i c_i d_{s+i}|^2
// over the corrections d (acc: corrections already applied in earlier passes), by banded
// Cholesky of the normal equations. `steps` holds the F - 1 first differences of the current
// trajectory; the p-th differences are the (p-1)-th differences of those.
class BandedSmoother {
public:
    void solve(const std::vector<Eigen::Matrix3d>& H, const std::vector<Eigen::Vector3d>& acc,
               const std::vector<Eigen::Vector3d>& steps, int p, double lambda, std::vector<Eigen::Vector3d>& d,
               double floor = 0.0) {
        const int F = static_cast<int>(H.size());
        d.assign(F, Eigen::Vector3d::Zero());
        if (F <= p) return;
        const auto c = difference_coefficients(p);
        const auto cs = difference_coefficients(p - 1);
        band_.assign(F, {});
        for (auto& row : band_)
            for (auto& b : row) b.setZero();
        b_.assign(F, Eigen::Vector3d::Zero());
        diag_.resize(F);
        const double eps = 1e-6 * lambda + floor;
        for (int f = 0; f < F; ++f) {
            band_[f][0] = H[f];
            band_[f][0].diagonal().array() += eps;
            b_[f] = -band_[f][0] * acc[f];
        }
        for (int s = 0; s + p < F; ++s) {
            Eigen::Vector3d a = Eigen::Vector3d::Zero();
            for (int i = 0; i < p; ++i) a += cs[i] * steps[s + i];
            for (int i = 0; i <= p; ++i) {
                b_[s + i] -= lambda * c[i] * a;
                for (int j = 0; j <= i; ++j) band_[s + i][i - j].diagonal().array() += lambda * c[i] * c[j];
            }
        }
        // A = L L^T with L block lower-banded: L[f][k] is block (f, f - k).
        L_.assign(F, {});
        for (int f = 0; f < F; ++f) {
            for (int k = std::min(p, f); k >= 1; --k) {
                const int j = f - k;
                Eigen::Matrix3d r = band_[f][k];
                for (int m = k + 1; m <= p && j - (m - k) >= 0 && f - m >= 0; ++m) r -= L_[f][m] * L_[j][m - k].transpose();
                L_[f][k] = diag_[j].matrixL().solve(r.transpose()).transpose();
            }
            Eigen::Matrix3d r = band_[f][0];
            for (int m = 1; m <= std::min(p, f); ++m) r -= L_[f][m] * L_[f][m].transpose();
            diag_[f].compute(r);
        }
        y_.assign(F, Eigen::Vector3d::Zero());
        for (int f = 0; f < F; ++f) {
            Eigen::Vector3d r = b_[f];
            for (int k = 1; k <= std::min(p, f); ++k) r -= L_[f][k] * y_[f - k];
            y_[f] = diag_[f].matrixL().solve(r);
        }
        for (int f = F - 1; f >= 0; --f) {
            Eigen::Vector3d r = y_[f];
            for (int k = 1; k <= p && f + k < F; ++k) r -= L_[f + k][k].transpose() * d[f + k];
            d[f] = diag_[f].matrixU().solve(r);
        }
    }

private:
    std::vector<std::array<Eigen::Matrix3d, kMaxOrder + 1>> band_, L_;
    std::vector<Eigen::LLT<Eigen::Matrix3d>> diag_;
    std::vector<Eigen::Vector3d> b_, y_;
};

}  // namespace

double estimate_target_noise(const JointTargets& t) {
    std::vector<double> v;
    const bool has_bridged = t.bridged.size() == t.positions.size();
    auto measured = [&](int f, int j) {
        return t.has(f, j) && !(has_bridged && t.bridged[static_cast<std::size_t>(f) * t.joints + j]);
    };
    for (int j = 0; j < t.joints; ++j) {
        if (!t.targeted(j)) continue;
        for (int f = 0; f + 3 < t.frames; ++f) {
            if (!measured(f, j) || !measured(f + 1, j) || !measured(f + 2, j) || !measured(f + 3, j)) continue;
            const Eigen::Vector3d d3 = t.at(f + 3, j) - 3 * t.at(f + 2, j) + 3 * t.at(f + 1, j) - t.at(f, j);
            for (int k = 0; k < 3; ++k) v.push_back(std::abs(d3[k]));
        }
    }
    if (v.size() < 8) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2] / 0.6745 / std::sqrt(20.0);
}

void smooth_in_joint_space(Clip& clip, const std::vector<std::optional<Hinge>>& hinges,
                           const std::vector<Eigen::Matrix3d>& information, double noise_m,
                           const TemporalOptions& options) {
    const int F = clip.frame_count(), n = clip.joint_count();
    if (static_cast<int>(hinges.size()) != n || information.size() != static_cast<std::size_t>(F) * (n + 1))
        throw Error("temporal solve: one hinge entry per joint and joint_count() + 1 information blocks per frame expected");
    if (!(noise_m > 0)) throw Error("temporal solve: the reference noise must be positive");
    if (options.order < 2 || options.order > kMaxOrder) throw Error("temporal solve: order must be 2 or 3");
    if (F <= options.order || !(clip.rate > 0)) return;
    const int p = options.order;
    const double dt_p = std::pow(1.0 / clip.rate, p);
    // The prior's weight for a node whose information is h-bar on average: the same cut-off for
    // every node, as if each target were smoothed alone.
    const double lambda = std::pow(noise_m / (options.spread * dt_p), 2);
    auto typical = [&](const std::vector<Eigen::Matrix3d>& h, double dims) {
        double sum = 0;
        int count = 0;
        for (const auto& m : h)
            if (m.trace() > 0) sum += m.trace() / dims, ++count;
        return count ? sum / count : 0.0;
    };
    auto info = [&](int f, int node) -> const Eigen::Matrix3d& { return information[static_cast<std::size_t>(f) * (n + 1) + node]; };

    // Parent world rotations of the per-frame solution: the information is in world increments.
    std::vector<Eigen::Matrix3d> world(static_cast<std::size_t>(F) * n);
    for (int f = 0; f < F; ++f)
        for (int j = 0; j < n; ++j) {
            const int a = clip.skeleton.joints[j].parent;
            const Eigen::Matrix3d local = clip.rotation(f, j).toRotationMatrix();
            world[static_cast<std::size_t>(f) * n + j] = a < 0 ? local : Eigen::Matrix3d(world[static_cast<std::size_t>(f) * n + a] * local);
        }

    BandedSmoother smoother;
    std::vector<Eigen::Matrix3d> H(F);
    std::vector<Eigen::Vector3d> acc(F), steps(F > 0 ? F - 1 : 0), d;
    // Root translation: linear, one pass is exact.
    for (int f = 0; f < F; ++f) H[f] = info(f, 0), acc[f].setZero();
    for (int f = 0; f + 1 < F; ++f) steps[f] = clip.translation(f + 1, 0) - clip.translation(f, 0);
    smoother.solve(H, acc, steps, p, lambda * typical(H, 3), d, options.information_floor * typical(H, 3));
    for (int f = 0; f < F; ++f) clip.translation(f, 0) += d[f];

    for (int j = 0; j < n; ++j) {
        const int a = clip.skeleton.joints[j].parent;
        bool constrained = false;
        for (int f = 0; f < F && !constrained; ++f) constrained = info(f, j + 1).trace() > 0;
        if (!constrained) continue;  // nothing below it is targeted: it keeps its rotation
        const bool hinge = hinges[j].has_value() && j > 0;
        for (int f = 0; f < F; ++f) {
            acc[f].setZero();
            if (hinge) {
                H[f].setZero();
                H[f](0, 0) = info(f, j + 1).trace();  // h a a^T for the world axis a
            } else {
                const Eigen::Matrix3d Rp = a < 0 ? Eigen::Matrix3d::Identity() : world[static_cast<std::size_t>(f) * n + a];
                H[f] = Rp.transpose() * info(f, j + 1) * Rp;
            }
        }
        if (hinge) {
            const Hinge& h = *hinges[j];
            std::vector<double> angle(F);
            for (int f = 0; f < F; ++f) angle[f] = hinge_angle(clip.rotation(f, j), h.axis);
            for (int f = 0; f + 1 < F; ++f) steps[f] = Eigen::Vector3d(angle[f + 1] - angle[f], 0, 0);
            smoother.solve(H, acc, steps, p, lambda * typical(H, 1), d, options.information_floor * typical(H, 1));
            const double lo = h.min_degrees * M_PI / 180, hi = h.max_degrees * M_PI / 180;
            for (int f = 0; f < F; ++f)
                clip.rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(std::clamp(angle[f] + d[f].x(), lo, hi), h.axis));
            continue;
        }
        const double lambda_node = lambda * typical(H, 3);
        for (int pass = 0; pass < std::max(1, options.passes); ++pass) {
            for (int f = 0; f + 1 < F; ++f) steps[f] = log_map(clip.rotation(f + 1, j) * clip.rotation(f, j).conjugate());
            smoother.solve(H, acc, steps, p, lambda_node, d, options.information_floor * typical(H, 3));
            for (int f = 0; f < F; ++f) {
                clip.rotation(f, j) = (exp_map(d[f]) * clip.rotation(f, j)).normalized();
                acc[f] += d[f];
            }
        }
    }
    for (int f = 1; f < F; ++f)
        for (int j = 0; j < n; ++j) clip.rotation(f, j) = same_hemisphere(clip.rotation(f, j), clip.rotation(f - 1, j));
}

void smooth_targets(JointTargets& t, double noise_m, const TemporalOptions& options) {
    if (!(t.rate > 0) || t.frames <= options.order) return;
    const int p = options.order;
    const double lambda = std::pow(noise_m / (options.spread * std::pow(1.0 / t.rate, p)), 2);
    const bool shaped = t.shapes.size() == t.positions.size();
    const bool has_bridged = t.bridged.size() == t.positions.size();
    BandedSmoother smoother;
    std::vector<Eigen::Matrix3d> H(t.frames);
    std::vector<Eigen::Vector3d> acc(t.frames, Eigen::Vector3d::Zero()), steps(t.frames - 1), held(t.frames), d;
    for (int j = 0; j < t.joints; ++j) {
        if (!t.targeted(j)) continue;
        Eigen::Vector3d last = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        for (int f = 0; f < t.frames; ++f) {
            const std::size_t k = static_cast<std::size_t>(f) * t.joints + j;
            const bool seen = t.has(f, j);
            if (seen) last = t.at(f, j);
            held[f] = last;
            const double w = !seen ? 0.0 : has_bridged && t.bridged[k] ? 0.1 : 1.0;
            H[f] = w * (shaped ? t.shapes[k] : Eigen::Matrix3d::Identity());
        }
        int first = 0;
        while (first < t.frames && !held[first].allFinite()) ++first;
        if (first == t.frames) continue;
        for (int f = 0; f < first; ++f) held[f] = held[first];
        for (int f = 0; f + 1 < t.frames; ++f) steps[f] = held[f + 1] - held[f];
        smoother.solve(H, acc, steps, p, lambda, d);
        for (int f = 0; f < t.frames; ++f)
            if (t.has(f, j)) t.at(f, j) = held[f] + d[f];
    }
}

void temporal_solve(const JointTargets& measured, const std::vector<std::optional<Hinge>>& hinges, const IkOptions& ik,
                    int threads, double noise_m, const TemporalOptions& options, Clip& clip,
                    std::vector<Eigen::Matrix3d>& information, JointTargets* fitted) {
    JointTargets smoothed;
    if (options.smooth_targets) {
        smoothed = measured;
        smooth_targets(smoothed, noise_m, options);
        solve_frames(smoothed, hinges, ik, threads, clip, {}, &information, true);
    }
    const JointTargets& targets = options.smooth_targets ? smoothed : measured;
    smooth_in_joint_space(clip, hinges, information, noise_m, options);
    for (int round = 1; round < options.rounds; ++round) {
        solve_frames(targets, hinges, ik, threads, clip, {}, &information, true);
        smooth_in_joint_space(clip, hinges, information, noise_m, options);
    }
    if (fitted) *fitted = targets;
}

}  // namespace huecap
