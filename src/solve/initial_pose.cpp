// The analytic first guess of IkSolver (see ik_solver.hpp): joint by joint from the root, each
// rotation from the directions to the nearest targeted descendants.
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "ik_solver_impl.hpp"

namespace huecap {

namespace {

// Rotation R minimising sum w |R r_i - u_i|^2 (Kabsch). Returns false when the vectors are
// (nearly) collinear, so the rotation about their line is not fixed by them.
bool kabsch(const Eigen::Vector3d* r, const Eigen::Vector3d* u, const double* w, int m, Eigen::Matrix3d& R) {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int i = 0; i < m; ++i) C.noalias() += w[i] * u[i] * r[i].transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    if (!(s(1) > 1e-3 * s(0))) return false;
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    R = svd.matrixU() * D * svd.matrixV().transpose();
    return true;
}

}  // namespace

void IkSolver::Impl::guess(const Eigen::Vector3d* t, SkeletonPose& pose) {
    for (int k = 0; k < n_; ++k) {
        const int a = parent_[k];
        const Eigen::Matrix3d Rp = a < 0 ? Eigen::Matrix3d::Identity() : R_[a];
        if (a >= 0) p_[k] = p_[a] + R_[a] * offset_[k];
        int m = 0;
        for (int gi = guide_begin_[k]; gi < guide_begin_[k + 1]; ++gi) {
            const int d = guide_joint_[gi];
            if (!(w_[d] > 0)) continue;
            guide_r_[m] = guide_rest_[gi];
            guide_u_[m] = t[d];
            guide_w_[m] = w_[d];
            ++m;
        }
        bool root_placed = true;
        if (a < 0) {
            if (w_[0] > 0) {
                p_[0] = t[0];
            } else if (m > 0) {
                // Place the root with the rotation: centre both point sets.
                root_placed = false;
                double W = 0;
                Eigen::Vector3d rc = Eigen::Vector3d::Zero(), uc = Eigen::Vector3d::Zero();
                for (int i = 0; i < m; ++i) W += guide_w_[i], rc += guide_w_[i] * guide_r_[i], uc += guide_w_[i] * guide_u_[i];
                rc /= W, uc /= W;
                for (int i = 0; i < m; ++i) guide_r_[i] -= rc, guide_u_[i] -= uc;
                guide_r_[m] = rc;  // kept to place the root below
                guide_u_[m] = uc;
            } else {
                p_[0] = pose.root_position;
            }
        }
        if (root_placed)
            for (int i = 0; i < m; ++i) guide_u_[i] -= p_[k];

        Eigen::Matrix3d Rw = Rp * pose.rotations[k].toRotationMatrix();  // warm start
        if (m > 0 && hinge_[k]) {
            // The angle about the axis that best aligns the rest vectors (1-D Kabsch).
            const Eigen::Vector3d& ax = axis_[k];
            double sin_sum = 0, cos_sum = 0;
            for (int i = 0; i < m; ++i) {
                const Eigen::Vector3d u = Rp.transpose() * guide_u_[i];
                const Eigen::Vector3d rp = guide_r_[i] - ax * ax.dot(guide_r_[i]);
                const Eigen::Vector3d up = u - ax * ax.dot(u);
                sin_sum += guide_w_[i] * ax.dot(rp.cross(up));
                cos_sum += guide_w_[i] * rp.dot(up);
            }
            const double angle = std::clamp(std::atan2(sin_sum, cos_sum), min_angle_[k], max_angle_[k]);
            pose.hinge_angles[k] = angle;
            pose.rotations[k] = Eigen::Quaterniond(Eigen::AngleAxisd(angle, ax));
            Rw = Rp * pose.rotations[k].toRotationMatrix();
        } else if (m > 0) {
            Eigen::Matrix3d K;
            if (m >= 2 && kabsch(guide_r_.data(), guide_u_.data(), guide_w_.data(), m, K)) {
                Rw = K;
            } else {
                // One direction: the shortest swing from the warm start.
                int best = 0;
                for (int i = 1; i < m; ++i)
                    if (guide_w_[i] * guide_u_[i].norm() > guide_w_[best] * guide_u_[best].norm()) best = i;
                const Eigen::Vector3d v = Rw * guide_r_[best];
                const Eigen::Vector3d& u = guide_u_[best];
                if (v.norm() > 0 && u.norm() > 0)
                    Rw = Eigen::Quaterniond::FromTwoVectors(v, u).toRotationMatrix() * Rw;
                const int c = twist_hinge_[k];
                if (c >= 0 && root_placed) {
                    const int g = guide_joint_[guide_begin_[c]];
                    if (w_[c] > 0 && w_[g] > 0) {
                        const Eigen::Vector3d upper = t[c] - p_[k], lower = t[g] - t[c];
                        const Eigen::Vector3d normal = upper.cross(lower);
                        if (normal.norm() > 0.1 * upper.norm() * lower.norm()) {
                            const Eigen::Vector3d along = upper.normalized();
                            const Eigen::Vector3d now = Rw * axis_[c];
                            const Eigen::Vector3d a_perp = now - along * along.dot(now);
                            const Eigen::Vector3d n_perp = normal - along * along.dot(normal);
                            const double twist = std::atan2(along.dot(a_perp.cross(n_perp)), a_perp.dot(n_perp));
                            Rw = Eigen::AngleAxisd(twist, along).toRotationMatrix() * Rw;
                        }
                    }
                }
            }
            pose.rotations[k] = Eigen::Quaterniond(Rp.transpose() * Rw).normalized();
        }
        if (!root_placed) p_[0] = guide_u_[m] - Rw * guide_r_[m];
        if (a < 0) pose.root_position = p_[0];
        R_[k] = Rp * pose.rotations[k].toRotationMatrix();
    }
}

}  // namespace huecap
