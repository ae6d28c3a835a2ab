// The built-in motions are plausible human movement on the shipped paper15 skeleton: feet on
// the floor and not sliding, knees and elbows bending about their hinge axes within range.
#include <gtest/gtest.h>

#include <cmath>

#include "huecap/error.hpp"
#include "huecap/io/builtin_motions.hpp"
#include "huecap/io/read.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace {

using namespace huecap;

double angle_at(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return 180.0 - std::acos(std::clamp((a - b).normalized().dot((c - b).normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(BuiltinMotions, SkeletonIsTheShippedPaper15) {
    const Skeleton mine = paper15_skeleton();
    const Skeleton shipped = find_skeleton_template("paper15").skeleton;
    ASSERT_EQ(mine.joint_count(), shipped.joint_count());
    for (int j = 0; j < mine.joint_count(); ++j) {
        EXPECT_EQ(mine.joints[j].name, shipped.joints[j].name);
        EXPECT_EQ(mine.joints[j].parent, shipped.joints[j].parent);
        EXPECT_LT((mine.joints[j].offset - shipped.joints[j].offset).norm(), 1e-12) << mine.joints[j].name;
        EXPECT_EQ(mine.joints[j].end_site.has_value(), shipped.joints[j].end_site.has_value());
    }
}

TEST(BuiltinMotions, WalkKeepsFeetOnTheFloorAndMovesForward) {
    const Clip walk = builtin_walk();
    ASSERT_EQ(walk.frame_count(), 90);
    const Skeleton& s = walk.skeleton;
    const int la = s.find("l_ankle"), ra = s.find("r_ankle"), lk = s.find("l_knee"), lh = s.find("l_hip");
    const SkeletonTemplate tpl = find_skeleton_template("paper15");
    double max_knee = 0, min_knee = 180;
    std::vector<Eigen::Isometry3d> t, prev;
    for (int f = 0; f < walk.frame_count(); ++f) {
        world_transforms(walk, f, t);
        // The lower sole point is on the floor (sole points 5 cm below the ankle).
        const double sole = std::min(t[la].translation().y(), t[ra].translation().y()) - 0.05;
        EXPECT_GT(sole, -0.03) << f;
        const double knee = angle_at(t[lh].translation(), t[lk].translation(), t[la].translation());
        max_knee = std::max(max_knee, knee);
        min_knee = std::min(min_knee, knee);
        // Knees rotate about their hinge axis only.
        const Eigen::AngleAxisd aa(walk.rotation(f, lk));
        if (aa.angle() > 1e-6) {
            EXPECT_GT(std::abs(aa.axis().dot(tpl.hinges[lk]->axis)), 1 - 1e-9);
        }
        // A planted foot does not slide: the lower ankle moves little between frames.
        if (f > 0) {
            const int stance = t[la].translation().y() < t[ra].translation().y() ? la : ra;
            if (std::abs(t[stance].translation().y() - prev[stance].translation().y()) < 1e-3) {
                const Eigen::Vector3d d = t[stance].translation() - prev[stance].translation();
                EXPECT_LT(std::hypot(d.x(), d.z()), 0.01) << f;
            }
        }
        prev = t;
    }
    EXPECT_GT(max_knee, 50.0);
    EXPECT_LT(min_knee, 10.0);
    const double distance = walk.translation(89, 0).z() - walk.translation(0, 0).z();
    EXPECT_GT(distance / (89 / 30.0), 1.0);
    EXPECT_LT(distance / (89 / 30.0), 1.6);
}

TEST(BuiltinMotions, SquatBendsKneesWithHeelsDown) {
    const Clip squat = builtin_squat({30.0, 2.0});
    const Skeleton& s = squat.skeleton;
    const int la = s.find("l_ankle"), lk = s.find("l_knee"), lh = s.find("l_hip"), toe = s.find("l_toe");
    double deepest = 0;
    for (int f = 0; f < squat.frame_count(); ++f) {
        const auto p = world_positions(squat, f);
        deepest = std::max(deepest, angle_at(p[lh], p[lk], p[la]));
        EXPECT_NEAR(p[la].y(), 0.068, 0.005) << f;  // heel down: ankle at its standing height
        EXPECT_NEAR(p[toe].y(), 0.018, 0.005) << f;
        EXPECT_NEAR(squat.translation(f, 0).z(), 0.0, 1e-9);
    }
    EXPECT_NEAR(deepest, 100.0, 1.0);
}

TEST(BuiltinMotions, ReadMotionTakesBuiltinNames) {
    const Clip walk = read_motion("builtin:walk");
    EXPECT_EQ(walk.joint_count(), 18);
    EXPECT_GT(walk.frame_count(), 0);
    EXPECT_THROW(read_motion("builtin:moonwalk"), Error);
    try {
        builtin_motion("moonwalk");
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("builtin:squat"), std::string::npos);
    }
}

}  // namespace
