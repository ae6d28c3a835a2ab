#include "huecap/solve/joint_centre_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace huecap {

JointCentreFit fit_joint_centre(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b,
                                int max_frames) {
    JointCentreFit fit;
    std::vector<int> both;
    for (std::size_t f = 0; f < a.size() && f < b.size(); ++f)
        if (a[f].translation().allFinite() && b[f].translation().allFinite()) both.push_back(static_cast<int>(f));
    if (both.empty()) return fit;
    std::vector<int> frames;
    const int n = std::min<int>(static_cast<int>(both.size()), std::max(1, max_frames));
    for (int i = 0; i < n; ++i) frames.push_back(both[static_cast<std::size_t>(static_cast<long long>(i) * both.size() / n)]);
    fit.frames = static_cast<int>(both.size());

    // Normal equations of the data term in x = [c_a; c_b]: rows [R_a, -R_b], right side t_b - t_a.
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Vector3d m_a = Eigen::Vector3d::Zero(), m_b = Eigen::Vector3d::Zero();
    for (int f : frames) {
        Eigen::Matrix<double, 3, 6> J;
        J.leftCols<3>() = a[f].linear();
        J.rightCols<3>() = -b[f].linear();
        const Eigen::Vector3d r = b[f].translation() - a[f].translation();
        H += J.transpose() * J;
        g += J.transpose() * r;
        const Eigen::Vector3d mid = 0.5 * (a[f].translation() + b[f].translation());
        m_a += a[f].inverse() * mid, m_b += b[f].inverse() * mid;
    }
    m_a /= n, m_b /= n;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(H);
    fit.hinge_ratio = eig.eigenvalues()(0) / std::max(eig.eigenvalues()(5), 1e-12);
    const Eigen::Vector3d axis = eig.eigenvectors().col(0).head<3>();
    if (axis.norm() > 1e-9) fit.axis_in_a = axis.normalized();
    const double lambda = 1e-4 * n;
    Eigen::Matrix<double, 6, 1> prior;
    prior << m_a, m_b;
    const Eigen::Matrix<double, 6, 6> A = H + lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(g + lambda * prior);
    fit.in_a = x.head<3>(), fit.in_b = x.tail<3>();
    double s2 = 0;
    for (int f : both) s2 += (a[f] * fit.in_a - b[f] * fit.in_b).squaredNorm();
    fit.rms_m = std::sqrt(s2 / static_cast<double>(both.size()));
    return fit;
}

}  // namespace huecap
