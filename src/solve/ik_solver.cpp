#include "ik_solver_impl.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/error.hpp"

namespace huecap {

namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

// Rotation by the vector w (axis times angle).
Eigen::Quaterniond exp_map(const Eigen::Vector3d& w) {
    const double angle = w.norm();
    if (angle < 1e-12) return Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

}  // namespace

SkeletonPose SkeletonPose::rest(int joints) {
    SkeletonPose p;
    p.rotations.assign(joints, Eigen::Quaterniond::Identity());
    p.hinge_angles.assign(joints, 0.0);
    return p;
}

IkSolver::IkSolver(const Skeleton& skeleton, const std::vector<std::optional<Hinge>>& hinges,
                   const std::vector<double>& weights, const IkOptions& options)
    : impl_(std::make_unique<Impl>(skeleton, hinges, weights, options)) {}
IkSolver::~IkSolver() = default;
IkSolver::IkSolver(IkSolver&&) noexcept = default;
IkSolver& IkSolver::operator=(IkSolver&&) noexcept = default;

FrameFit IkSolver::solve(const Eigen::Vector3d* targets, SkeletonPose& pose, const std::uint8_t* bridged,
                         const Eigen::Matrix3d* shapes) {
    return impl_->solve(targets, pose, bridged, shapes);
}
const std::vector<Eigen::Vector3d>& IkSolver::positions() const { return impl_->p_; }
const std::vector<Eigen::Matrix3d>& IkSolver::world_rotations() const { return impl_->R_; }
int IkSolver::joint_count() const { return impl_->n_; }

void IkSolver::information(std::vector<Eigen::Matrix3d>& per_node) const {
    Impl& m = *impl_;
    per_node.resize(m.n_ + 1);
    if (m.solved_targets_ == 0) {
        for (auto& h : per_node) h.setZero();
        return;
    }
    m.build_normal_equations(m.last_targets_.data());  // at the solution, not where the last step began
    for (int node = 0; node <= m.n_; ++node) {
        if (!m.active_[node]) {
            per_node[node].setZero();
        } else if (node > 0 && m.hinge_[node - 1]) {
            const Eigen::Vector3d& a = m.hinge_world_axis_[node - 1];
            per_node[node] = a.dot(m.Hd0_[node] * a) * a * a.transpose();
        } else {
            per_node[node] = m.Hd0_[node];
        }
    }
}

void IkSolver::marginal_information(std::vector<Eigen::Matrix3d>& per_node) const {
    information(per_node);  // the normal equations at the solution, and the conditional blocks
    Impl& m = *impl_;
    if (m.solved_targets_ == 0) return;
    const int nodes = m.n_ + 1;
    // One unknown per hinge (about its world axis), three per other node; the dense system. Only
    // the hinges' blocks are replaced: a ball joint's twist that nothing fixes would otherwise
    // read as no information at all and leave it to the prior alone.
    std::vector<int> start(nodes, -1);
    int dim = 0;
    for (int node = 0; node < nodes; ++node)
        if (m.active_[node]) start[node] = dim, dim += node > 0 && m.hinge_[node - 1] ? 1 : 3;
    auto basis = [&](int node) -> Eigen::MatrixXd {
        if (node > 0 && m.hinge_[node - 1]) return m.hinge_world_axis_[node - 1];
        return Eigen::Matrix3d::Identity();
    };
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
    for (int node = 0; node < nodes; ++node) {
        if (!m.active_[node]) continue;
        const Eigen::MatrixXd B = basis(node);
        H.block(start[node], start[node], B.cols(), B.cols()) = B.transpose() * m.Hd0_[node] * B;
        for (int i = m.anc_begin_[node]; i < m.anc_begin_[node + 1]; ++i) {
            const int an = m.anc_[i];
            if (!m.active_[an]) continue;
            const Eigen::MatrixXd A = basis(an);
            const Eigen::MatrixXd block = B.transpose() * m.Hoff0_[i] * A;
            H.block(start[node], start[an], B.cols(), A.cols()) = block;
            H.block(start[an], start[node], A.cols(), B.cols()) = block.transpose();
        }
    }
    // Directions no target fixes (a bone's twist with one target below) get a tiny prior instead
    // of an infinite variance.
    const double damping = 1e-9 * std::max(H.diagonal().maxCoeff(), 1e-300);
    H.diagonal().array() += damping;
    const Eigen::MatrixXd covariance = H.ldlt().solve(Eigen::MatrixXd::Identity(dim, dim));
    for (int node = 0; node < nodes; ++node) {
        if (!m.active_[node]) continue;
        if (node > 0 && m.hinge_[node - 1]) {
            const Eigen::Vector3d& a = m.hinge_world_axis_[node - 1];
            per_node[node] = a * a.transpose() / std::max(covariance(start[node], start[node]), 1e-300);
        }
    }
}

IkSolver::Impl::Impl(const Skeleton& skeleton, const std::vector<std::optional<Hinge>>& hinges,
                     const std::vector<double>& weights, const IkOptions& options)
    : n_(skeleton.joint_count()), options_(options) {
    skeleton.validate();
    if (static_cast<int>(weights.size()) != n_ || static_cast<int>(hinges.size()) != n_)
        throw Error("IK solver: one weight and one hinge entry per joint expected");
    if (std::none_of(weights.begin(), weights.end(), [](double w) { return w > 0; }))
        throw Error("IK solver: no joint has a target");
    for (const auto& j : skeleton.joints) {
        parent_.push_back(j.parent);
        offset_.push_back(j.offset);
    }
    weight_ = weights;
    for (int j = 0; j < n_; ++j) {
        const bool h = hinges[j].has_value() && j > 0;
        hinge_.push_back(h);
        axis_.push_back(h ? hinges[j]->axis : Eigen::Vector3d::UnitX());
        min_angle_.push_back(h ? hinges[j]->min_degrees * M_PI / 180 : -M_PI);
        max_angle_.push_back(h ? hinges[j]->max_degrees * M_PI / 180 : M_PI);
    }

    // Guides: walk each joint's subtree, stopping at targeted joints away from it.
    const double tiny = 1e-9 * std::max(1.0, skeleton.rest_height());
    const auto children = [&](int j) { return skeleton.children(j); };
    guide_begin_.push_back(0);
    for (int k = 0; k < n_; ++k) {
        std::vector<std::pair<int, Eigen::Vector3d>> stack;
        for (int c : children(k)) stack.emplace_back(c, offset_[c]);
        while (!stack.empty()) {
            const auto [j, rest] = stack.back();
            stack.pop_back();
            if (weight_[j] > 0 && rest.norm() > tiny) {
                guide_joint_.push_back(j);
                guide_rest_.push_back(rest);
                continue;
            }
            for (int c : children(j)) stack.emplace_back(c, rest + offset_[c]);
        }
        guide_begin_.push_back(static_cast<int>(guide_joint_.size()));
    }
    // A joint whose only guide is a hinge child that has a guide of its own is twisted by the
    // plane the three make.
    twist_hinge_.assign(n_, -1);
    for (int k = 0; k < n_; ++k) {
        if (guide_begin_[k + 1] - guide_begin_[k] != 1) continue;
        const int c = guide_joint_[guide_begin_[k]];
        if (parent_[c] == k && hinge_[c] && guide_begin_[c + 1] > guide_begin_[c]) twist_hinge_[k] = c;
    }
    // Ancestor lists of the nodes (node 0: translation, node j + 1: joint j).
    anc_begin_.push_back(0);
    anc_begin_.push_back(0);  // node 0 has no ancestors
    for (int j = 0; j < n_; ++j) {
        std::vector<int> path;
        for (int a = parent_[j]; a >= 0; a = parent_[a]) path.push_back(a + 1);
        path.push_back(0);
        std::reverse(path.begin(), path.end());
        anc_.insert(anc_.end(), path.begin(), path.end());
        anc_begin_.push_back(static_cast<int>(anc_.size()));
        max_depth_ = std::max(max_depth_, static_cast<int>(path.size()));
    }
    const int nodes = n_ + 1;
    w_.assign(n_, 0.0);
    W_.assign(n_, Eigen::Matrix3d::Zero());
    last_targets_.assign(n_, Eigen::Vector3d::Zero());
    R_.assign(n_, Eigen::Matrix3d::Identity());
    R_base_ = R_;
    p_.assign(n_, Eigen::Vector3d::Zero());
    r_.assign(n_, Eigen::Vector3d::Zero());
    mT0_.assign(n_, Eigen::Matrix3d::Zero());
    mT1_ = mT2_ = mT0_;
    mG0_.assign(n_, Eigen::Vector3d::Zero());
    mG1_ = mG0_;
    active_.assign(nodes, 0);
    Hd_.assign(nodes, Eigen::Matrix3d::Zero());
    Hd0_ = Dinv_ = Hd_;
    Hoff_.assign(anc_.size(), Eigen::Matrix3d::Zero());
    Hoff0_ = Hoff_;
    L_.assign(max_depth_, Eigen::Matrix3d::Zero());
    g_.assign(nodes, Eigen::Vector3d::Zero());
    g0_ = delta_ = g_;
    hinge_world_axis_.assign(n_, Eigen::Vector3d::UnitX());
    trial_ = SkeletonPose::rest(n_);
    const int max_guides = static_cast<int>(guide_joint_.size());
    guide_u_.assign(max_guides + 1, Eigen::Vector3d::Zero());
    guide_r_ = guide_u_;
    guide_w_.assign(max_guides + 1, 0.0);
}

void IkSolver::Impl::forward(const SkeletonPose& pose) {
    for (int j = 0; j < n_; ++j) {
        const Eigen::Matrix3d local = pose.rotations[j].toRotationMatrix();
        const int a = parent_[j];
        if (a < 0) {
            p_[j] = pose.root_position;
            R_[j] = local;
        } else {
            p_[j] = p_[a] + R_[a] * offset_[j];
            R_[j] = R_[a] * local;
        }
    }
}

double IkSolver::Impl::cost(const Eigen::Vector3d* t) const {
    double e = 0;
    for (int j = 0; j < n_; ++j) {
        if (!(w_[j] > 0)) continue;
        const Eigen::Vector3d r = p_[j] - t[j];
        e += isotropic_ ? w_[j] * r.squaredNorm() : r.dot(W_[j] * r);
    }
    return e;
}

void IkSolver::Impl::build_normal_equations(const Eigen::Vector3d* t) {
    // Subtree moments, leaves first: the m*_ of joint j sum over its strict descendants i, with
    // P_i = [p_i]x: T0 = sum W_i, T1 = sum W_i P_i, T2 = sum P_i W_i P_i, G0 = sum W_i r_i,
    // G1 = sum p_i x W_i r_i.
    Eigen::Matrix3d T0_all = Eigen::Matrix3d::Zero();
    Eigen::Vector3d G0_all = Eigen::Vector3d::Zero();
    for (int j = 0; j < n_; ++j) {
        mT0_[j].setZero(), mT1_[j].setZero(), mT2_[j].setZero();
        mG0_[j].setZero(), mG1_[j].setZero();
    }
    for (int j = n_ - 1; j >= 0; --j) {
        const int a = parent_[j];
        if (a < 0) continue;
        Eigen::Matrix3d T0 = mT0_[j], T1 = mT1_[j], T2 = mT2_[j];
        Eigen::Vector3d G0 = mG0_[j], G1 = mG1_[j];
        if (w_[j] > 0) {
            r_[j] = p_[j] - t[j];
            const Eigen::Matrix3d P = cross_matrix(p_[j]);
            if (isotropic_) {
                const double w = w_[j];
                T0.diagonal().array() += w;
                T1.noalias() += w * P;
                T2.noalias() += w * (p_[j] * p_[j].transpose());  // w [p]x [p]x = w (p p^T - |p|^2 I)
                T2.diagonal().array() -= w * p_[j].squaredNorm();
                G0 += w * r_[j];
                G1 += w * p_[j].cross(r_[j]);
            } else {
                const Eigen::Matrix3d WP = W_[j] * P;
                const Eigen::Vector3d Wr = W_[j] * r_[j];
                T0 += W_[j];
                T1 += WP;
                T2.noalias() += P * WP;
                G0 += Wr;
                G1 += p_[j].cross(Wr);
            }
        }
        mT0_[a] += T0, mT1_[a] += T1, mT2_[a] += T2, mG0_[a] += G0, mG1_[a] += G1;
    }
    // The root: its own target counts for the translation only.
    T0_all = mT0_[0];
    G0_all = mG0_[0];
    if (w_[0] > 0) {
        r_[0] = p_[0] - t[0];
        const Eigen::Matrix3d W0 = isotropic_ ? Eigen::Matrix3d(w_[0] * Eigen::Matrix3d::Identity()) : W_[0];
        T0_all += W0;
        G0_all += W0 * r_[0];
    }
    active_[0] = T0_all.trace() > 0;
    Hd0_[0] = T0_all;
    g0_[0] = G0_all;
    for (int k = 0; k < n_; ++k) {
        const int node = k + 1;
        active_[node] = mT0_[k].trace() > 0;
        if (!active_[node]) continue;
        // With a_i = p_i - c and J_i = -[a_i]x for a rotation at a joint c:
        // H_kl = -sum [a_ik]x W_i [a_il]x = A_k - B_k [c_l]x, A_k = -T2 + C_k T1, B_k = T1^T + C_k T0
        // (C_k = [c_k]x); H_k0 = -B_k; g_k = G1 - c_k x G0.
        const Eigen::Matrix3d Ck = cross_matrix(p_[k]);
        const Eigen::Matrix3d A = -mT2_[k] + Ck * mT1_[k];
        const Eigen::Matrix3d B = mT1_[k].transpose() + Ck * mT0_[k];
        Hd0_[node] = A - B * Ck;
        g0_[node] = mG1_[k] - p_[k].cross(mG0_[k]);
        const int b = anc_begin_[node], e = anc_begin_[node + 1];
        for (int i = b; i < e; ++i) {
            const int an = anc_[i];
            Hoff0_[i] = an == 0 ? Eigen::Matrix3d(-B) : Eigen::Matrix3d(A - B * cross_matrix(p_[an - 1]));
        }
        if (hinge_[k]) hinge_world_axis_[k] = R_[k] * axis_[k];
    }
}

void IkSolver::Impl::solve_normal_equations(double lambda) {
    const int nodes = n_ + 1;
    for (int node = 0; node < nodes; ++node) {
        if (!active_[node]) continue;
        Hd_[node] = Hd0_[node];
        Hd_[node].diagonal().array() += lambda * Hd0_[node].trace() / 3 + 1e-12;
        g_[node] = g0_[node];
        for (int i = anc_begin_[node]; i < anc_begin_[node + 1]; ++i) Hoff_[i] = Hoff0_[i];
    }
    // Eliminate from the leaves up: every node couples only with its ancestors.
    for (int node = nodes - 1; node >= 0; --node) {
        if (!active_[node]) continue;
        const int k = node - 1;
        if (node > 0 && hinge_[k]) {
            const Eigen::Vector3d& a = hinge_world_axis_[k];
            Dinv_[node] = a * a.transpose() / std::max(a.dot(Hd_[node] * a), 1e-300);
        } else {
            Dinv_[node] = Hd_[node].inverse();
        }
        const int b = anc_begin_[node], d = anc_begin_[node + 1] - b;
        for (int j = 0; j < d; ++j) L_[j].noalias() = Hoff_[b + j].transpose() * Dinv_[node];
        for (int j = 0; j < d; ++j) {
            const int aj = anc_[b + j];
            for (int i = 0; i < j; ++i) Hoff_[anc_begin_[aj] + i].noalias() -= L_[j] * Hoff_[b + i];
            Hd_[aj].noalias() -= L_[j] * Hoff_[b + j];
            g_[aj].noalias() -= L_[j] * g_[node];
        }
    }
    for (int node = 0; node < nodes; ++node) {
        if (!active_[node]) {
            delta_[node].setZero();
            continue;
        }
        Eigen::Vector3d rhs = -g_[node];
        for (int i = anc_begin_[node]; i < anc_begin_[node + 1]; ++i) rhs.noalias() -= Hoff_[i] * delta_[anc_[i]];
        delta_[node].noalias() = Dinv_[node] * rhs;
    }
}

void IkSolver::Impl::apply_step(const SkeletonPose& from, SkeletonPose& to) const {
    to.root_position = from.root_position + delta_[0];
    for (int k = 0; k < n_; ++k) {
        const Eigen::Vector3d& d = delta_[k + 1];
        if (!active_[k + 1]) {
            to.rotations[k] = from.rotations[k];
            to.hinge_angles[k] = from.hinge_angles[k];
        } else if (hinge_[k]) {
            const double angle = std::clamp(from.hinge_angles[k] + hinge_world_axis_[k].dot(d), min_angle_[k], max_angle_[k]);
            to.hinge_angles[k] = angle;
            to.rotations[k] = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis_[k]));
        } else {
            // A world-frame increment at joint k, expressed in the parent's frame.
            const Eigen::Vector3d local = parent_[k] < 0 ? d : Eigen::Vector3d(R_base_[parent_[k]].transpose() * d);
            to.rotations[k] = (exp_map(local) * from.rotations[k]).normalized();
            to.hinge_angles[k] = from.hinge_angles[k];
        }
    }
}

FrameFit IkSolver::Impl::solve(const Eigen::Vector3d* targets, SkeletonPose& pose, const std::uint8_t* bridged,
                               const Eigen::Matrix3d* shapes) {
    FrameFit fit;
    isotropic_ = shapes == nullptr;
    for (int j = 0; j < n_; ++j) {
        w_[j] = targets[j].allFinite() ? weight_[j] * (bridged && bridged[j] ? options_.bridged_weight : 1.0) : 0.0;
        if (!isotropic_) W_[j] = w_[j] * shapes[j];
        fit.targets += w_[j] > 0;
        last_targets_[j] = targets[j];
    }
    solved_targets_ = fit.targets;
    if (fit.targets == 0) {
        forward(pose);
        return fit;
    }
    if (options_.analytic_guess) guess(targets, pose);
    forward(pose);
    double e = cost(targets);
    double lambda = options_.initial_damping;
    for (int it = 0; it < options_.max_iterations && e > options_.cost_tolerance; ++it) {
        build_normal_equations(targets);
        R_base_ = R_;
        const double e_before = e;
        bool accepted = false;
        double largest = 0;
        for (int attempt = 0; attempt < 6 && !accepted; ++attempt) {
            solve_normal_equations(lambda);
            largest = 0;
            for (const auto& d : delta_) largest = std::max(largest, d.cwiseAbs().maxCoeff());
            apply_step(pose, trial_);
            forward(trial_);
            const double e_trial = cost(targets);
            if (e_trial <= e) {
                accepted = true;
                e = e_trial;
                std::swap(pose.root_position, trial_.root_position);
                std::swap(pose.rotations, trial_.rotations);
                std::swap(pose.hinge_angles, trial_.hinge_angles);
                lambda = std::max(lambda * 0.1, 1e-9);
            } else {
                lambda *= 10;
            }
            if (largest < options_.step_tolerance) break;
        }
        fit.iterations = it + 1;
        if (!accepted || largest < options_.step_tolerance) break;
        if (e_before - e <= options_.relative_decrease * e_before) break;  // converged
    }
    forward(pose);
    fit.cost = e;
    return fit;
}

}  // namespace huecap
