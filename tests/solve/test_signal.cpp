// The signal steps before the IK: gap bridging, the zero-phase Butterworth low pass, bone
// calibration and bend angles, each against values worked out independently.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "huecap/error.hpp"
#include "huecap/solve/bend_angles.hpp"
#include "huecap/solve/butterworth.hpp"
#include "huecap/solve/calibration.hpp"
#include "huecap/solve/gap_filling.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

JointTargets line_targets(int frames, int joints) {
    JointTargets t;
    t.frames = frames;
    t.joints = joints;
    t.rate = 100;
    t.positions.assign(static_cast<std::size_t>(frames) * joints, Eigen::Vector3d::Zero());
    t.weights.assign(joints, 1.0);
    t.sources.assign(joints, "m");
    return t;
}

}  // namespace

TEST(GapFilling, CubicGapsAreBridgedExactlyAndLongOnesReported) {
    JointTargets t = line_targets(100, 1);
    auto truth = [](int f) { return Eigen::Vector3d(0.001 * f * f, 1.0 - 0.002 * f, 0.5); };
    for (int f = 0; f < 100; ++f) t.at(f, 0) = truth(f);
    const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
    for (int f = 20; f < 30; ++f) t.at(f, 0) = nan;  // 10 frames: bridged
    for (int f = 50; f < 80; ++f) t.at(f, 0) = nan;  // 30 frames: too long
    for (int f = 0; f < 3; ++f) t.at(f, 0) = nan;    // at the start: never extrapolated
    const auto gaps = fill_target_gaps(t, 12);
    ASSERT_EQ(gaps.size(), 3u);
    EXPECT_EQ(gaps[0].first, 0);
    EXPECT_FALSE(gaps[0].filled);
    EXPECT_EQ(gaps[1].first, 20);
    EXPECT_EQ(gaps[1].last, 29);
    EXPECT_TRUE(gaps[1].filled);
    EXPECT_EQ(gaps[2].length(), 30);
    EXPECT_FALSE(gaps[2].filled);
    // A quadratic is bridged within the error of one-sided slope estimates (0.001 m/frame^2).
    for (int f = 20; f < 30; ++f) EXPECT_LT((t.at(f, 0) - truth(f)).norm(), 0.01) << f;
    EXPECT_FALSE(t.has(60, 0));
    EXPECT_FALSE(t.has(1, 0));
}

TEST(Butterworth, PassesSlowMotionStopsFastNoiseAndHasNoLag) {
    const double rate = 120, n = 1200;
    std::vector<double> slow(n), fast(n), mixed(n);
    for (int i = 0; i < n; ++i) {
        slow[i] = std::sin(2 * M_PI * 1.0 * i / rate);
        fast[i] = std::sin(2 * M_PI * 30.0 * i / rate);
        mixed[i] = slow[i] + fast[i];
    }
    std::vector<double> at_cutoff(n);
    for (int i = 0; i < n; ++i) at_cutoff[i] = std::sin(2 * M_PI * 6.0 * i / rate);
    butterworth_zero_phase(mixed, 6.0, rate);
    butterworth_zero_phase(at_cutoff, 6.0, rate);
    double err = 0, peak = 0;
    for (int i = 200; i < n - 200; ++i) {
        err = std::max(err, std::abs(mixed[i] - slow[i]));  // no lag: compared sample by sample
        peak = std::max(peak, std::abs(at_cutoff[i]));
    }
    EXPECT_LT(err, 0.01);
    // The two passes together are -3 dB at the cutoff (the pass correction).
    EXPECT_NEAR(peak, 1 / std::sqrt(2.0), 0.02);
    std::vector<double> tiny{1, 2, 3};
    butterworth_zero_phase(tiny, 6, rate);
    EXPECT_EQ(tiny[1], 2);
    EXPECT_THROW(butterworth_zero_phase(slow, 70, rate), Error);
}

TEST(Butterworth, MarkerGapsStayGaps) {
    MarkerSequence m;
    m.names = {"a"};
    m.rate = 100;
    m.resize(100);
    for (int f = 0; f < 100; ++f) m.at(f, 0) = Eigen::Vector3f(f * 0.01f, 1, 0);
    m.at(50, 0) = missing_position();
    lowpass_markers(m, 8);
    EXPECT_TRUE(m.is_missing(50, 0));
    EXPECT_NEAR(m.at(25, 0).x(), 0.25f, 1e-4);  // a straight line passes unchanged
    EXPECT_NEAR(m.at(99, 0).x(), 0.99f, 1e-4);  // ends too (odd reflection)
}

TEST(Calibration, BoneLengthsAreMediansRobustToOutliers) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    Skeleton subject = t.skeleton;
    for (auto& j : subject.joints) j.offset *= 1.1;  // a taller subject
    SkeletonTemplate st = t;
    st.skeleton = subject;
    const Clip clip = test::synthetic_clip(st, 101, 30, 4);
    const MarkerSequence m = test::joints_as_markers(clip);
    JointTargets targets = line_targets(m.frame_count(), m.marker_count());
    for (int f = 0; f < m.frame_count(); ++f)
        for (int j = 0; j < m.marker_count(); ++j) targets.at(f, j) = m.at(f, j).cast<double>();
    for (int f = 0; f < 20; ++f) targets.at(f, subject.find("l_knee")) += Eigen::Vector3d(0.2, 0, 0);  // mislabelled
    const BoneCalibration c = calibrate_bone_lengths(t.skeleton, targets);
    for (int j = 1; j < subject.joint_count(); ++j)
        EXPECT_NEAR(c.skeleton.joints[j].offset.norm(), subject.joints[j].offset.norm(), 2e-6) << subject.joints[j].name;
    EXPECT_NEAR(c.overall_scale, 1.1, 1e-5);
    // Directions stay the template's.
    EXPECT_NEAR(c.skeleton.joints[subject.find("l_shoulder")].offset.normalized().dot(
                    t.skeleton.joints[subject.find("l_shoulder")].offset.normalized()), 1.0, 1e-12);
    JointTargets none = line_targets(5, subject.joint_count());
    for (auto& p : none.positions) p = Eigen::Vector3d::Constant(std::nan(""));
    EXPECT_THROW(calibrate_bone_lengths(t.skeleton, none), Error);
}

TEST(BendAngles, KnownPoseGivesKnownAngles) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    Clip clip;
    clip.skeleton = t.skeleton;
    clip.rate = 30;
    clip.resize(1);
    const Skeleton& s = t.skeleton;
    auto rot = [&](const char* joint, double deg, const Eigen::Vector3d& axis) {
        clip.rotation(0, s.find(joint)) = Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis));
    };
    rot("l_hip", -30, Eigen::Vector3d::UnitX());      // thigh forward 30 deg
    rot("l_knee", 40, Eigen::Vector3d::UnitX());      // knee bent 40 deg
    rot("r_hip", -20, Eigen::Vector3d::UnitZ());      // right thigh out 20 deg
    rot("l_elbow", 70, -Eigen::Vector3d::UnitY());    // elbow bent 70 deg
    rot("l_shoulder", -50, Eigen::Vector3d::UnitZ()); // arm down from horizontal by 50 deg
    rot("r_ankle", 15, Eigen::Vector3d::UnitX());    // toes down (plantarflexion)
    const BendAngles a = compute_bend_angles(clip, t.roles);
    auto get = [&](const char* name) {
        const int k = a.find(name);
        EXPECT_GE(k, 0) << name;
        return k < 0 ? std::nan("") : a.at(0, k);
    };
    EXPECT_NEAR(get("l_hip_flexion"), 30, 1e-9);
    EXPECT_NEAR(get("l_hip_abduction"), 0, 1e-9);
    EXPECT_NEAR(get("l_knee_flexion"), 40, 1e-9);
    EXPECT_NEAR(get("r_hip_abduction"), 20, 1e-9);
    EXPECT_NEAR(get("r_hip_flexion"), 0, 1e-9);
    EXPECT_NEAR(get("r_knee_flexion"), 0, 1e-9);
    EXPECT_NEAR(get("l_elbow_flexion"), 70, 1e-9);
    EXPECT_NEAR(get("l_shoulder_elevation"), 40, 1e-9);
    EXPECT_NEAR(get("r_shoulder_elevation"), 90, 1e-9);
    EXPECT_NEAR(get("trunk_lean_forward"), 0, 1e-9);
    // Toes down 15 deg on the right; the left foot turns with its bent shank, so 0 there.
    EXPECT_NEAR(get("r_ankle_dorsiflexion"), -15, 1e-9);
    EXPECT_NEAR(get("l_ankle_dorsiflexion"), 0, 1e-9);
    EXPECT_NEAR(a.root_positions[0].y(), s.joints[0].offset.y(), 1e-12);
}
