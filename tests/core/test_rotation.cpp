#include <gtest/gtest.h>

#include <random>

#include "huecap/rotation.hpp"

using namespace huecap;

namespace {
std::vector<RotationOrder> all_orders() {
    std::vector<RotationOrder> out;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                if (i != j && j != k && i != k)
                    out.push_back({static_cast<Axis>(i), static_cast<Axis>(j), static_cast<Axis>(k)});
    return out;
}
}  // namespace

TEST(Rotation, EulerComposesInListedOrder) {
    // ZXY: R = Rz * Rx * Ry applied to column vectors.
    const Eigen::Vector3d deg(30, 40, 50);
    const Eigen::Matrix3d expected =
        (Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(40 * M_PI / 180, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(50 * M_PI / 180, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    EXPECT_TRUE(euler_to_quaternion(kOrderZXY, deg).toRotationMatrix().isApprox(expected, 1e-12));
}

TEST(Rotation, EulerRoundTripsForAllSixOrders) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-179, 179), mid(-89, 89);
    for (const auto& order : all_orders()) {
        for (int n = 0; n < 200; ++n) {
            const Eigen::Vector3d deg(angle(rng), mid(rng), angle(rng));
            const Eigen::Vector3d back = quaternion_to_euler(order, euler_to_quaternion(order, deg));
            EXPECT_NEAR((back - deg).norm(), 0.0, 1e-8) << order_name(order);
        }
    }
}

TEST(Rotation, GimbalLockStillReproducesTheRotation) {
    for (const auto& order : all_orders()) {
        const Eigen::Quaterniond q = euler_to_quaternion(order, Eigen::Vector3d(20, 90, 35));
        const Eigen::Quaterniond back = euler_to_quaternion(order, quaternion_to_euler(order, q));
        EXPECT_NEAR(std::abs(back.dot(q)), 1.0, 1e-9) << order_name(order);
    }
}

TEST(Rotation, SameHemisphereFlipsOnlyWhenNeeded) {
    const Eigen::Quaterniond a(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
    const Eigen::Quaterniond minus(-a.w(), -a.x(), -a.y(), -a.z());
    EXPECT_GT(same_hemisphere(minus, Eigen::Quaterniond::Identity()).w(), 0);
    EXPECT_DOUBLE_EQ(same_hemisphere(a, Eigen::Quaterniond::Identity()).w(), a.w());
}
