#include "huecap/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace huecap {

namespace {
constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d unit_axis(Axis a) { return Eigen::Vector3d::Unit(static_cast<int>(a)); }
}  // namespace

char axis_letter(Axis axis) { return "XYZ"[static_cast<int>(axis)]; }

std::string order_name(const RotationOrder& order) {
    return {axis_letter(order[0]), axis_letter(order[1]), axis_letter(order[2])};
}

Eigen::Quaterniond euler_to_quaternion(const RotationOrder& order, const Eigen::Vector3d& degrees) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i)
        q = q * Eigen::Quaterniond(Eigen::AngleAxisd(degrees[i] * kDegToRad, unit_axis(order[i])));
    return q;
}

Eigen::Vector3d quaternion_to_euler(const RotationOrder& order, const Eigen::Quaterniond& q) {
    // Tait-Bryan decomposition R = R_i(a) R_j(b) R_k(c) with i, j, k distinct. The sign s is +1
    // for cyclic orders (XYZ, YZX, ZXY) and -1 for the others.
    const int i = static_cast<int>(order[0]);
    const int j = static_cast<int>(order[1]);
    const int k = static_cast<int>(order[2]);
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Eigen::Matrix3d m = q.normalized().toRotationMatrix();
    const double sb = std::clamp(s * m(i, k), -1.0, 1.0);
    double a, b, c;
    b = std::asin(sb);
    if (std::abs(sb) < 1.0 - 1e-12) {
        a = std::atan2(-s * m(j, k), m(k, k));
        c = std::atan2(-s * m(i, j), m(i, i));
    } else {
        // Gimbal lock: only a +/- c is defined; put it all in a.
        a = std::atan2(s * m(k, j), m(j, j));
        c = 0.0;
    }
    return Eigen::Vector3d(a, b, c) / kDegToRad;
}

Eigen::Vector3d nearest_equivalent_euler(const Eigen::Vector3d& angles, const Eigen::Vector3d& previous) {
    auto unwrap = [&](Eigen::Vector3d a) {
        for (int k = 0; k < 3; ++k) a[k] += 360.0 * std::round((previous[k] - a[k]) / 360.0);
        return a;
    };
    const Eigen::Vector3d first = unwrap(angles);
    const Eigen::Vector3d second = unwrap(Eigen::Vector3d(angles[0] + 180.0, 180.0 - angles[1], angles[2] + 180.0));
    return (second - previous).squaredNorm() < (first - previous).squaredNorm() ? second : first;
}

Eigen::Quaterniond same_hemisphere(const Eigen::Quaterniond& q, const Eigen::Quaterniond& previous) {
    if (q.dot(previous) < 0.0) return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
    return q;
}

}  // namespace huecap
