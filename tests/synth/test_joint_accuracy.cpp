// The joint comparison behind huecap demo's accuracy table: solved joints against the truth's,
// by body role, so a paper15 solve is judged the same way against a paper15 or a CMU-named
// truth. Expectations come from geometry built here (a bend of known angle), not from runs.
#include <gtest/gtest.h>

#include <cmath>

#include "huecap/error.hpp"
#include "huecap/io/builtin_motions.hpp"
#include "huecap/synth/accuracy.hpp"
#include "huecap/synth/synth.hpp"

namespace {

using namespace huecap;
using synth::JointTracks;

constexpr double kDeg = M_PI / 180.0;

// paper15 in its rest pose (T-pose, legs and arms straight) for `frames` frames, walking along
// +Z so that frames differ.
Clip paper15_clip(int frames) {
    Clip c;
    c.skeleton = paper15_skeleton();
    c.rate = 30.0;
    c.resize(frames);
    for (int f = 0; f < frames; ++f) c.translation(f, 0) += Eigen::Vector3d(0, 0, 0.04 * f);
    return c;
}

// The same body with CMU joint names and a CMU-like hierarchy (zero-length hip joints,
// clavicles between the spine and the upper arms, two spine joints), every joint playing a role
// where paper15 has it.
Clip cmu_named_clip(int frames) {
    const Skeleton p = paper15_skeleton();
    const auto at = p.rest_positions();
    auto pos = [&](const char* paper15_joint) { return at[static_cast<std::size_t>(p.find(paper15_joint))]; };
    struct Def {
        const char* name;
        const char* parent;
        Eigen::Vector3d world;
    };
    const Eigen::Vector3d pelvis = pos("pelvis"), chest = pos("chest");
    const std::vector<Def> defs = {
        {"Hips", nullptr, pelvis},
        {"LHipJoint", "Hips", pelvis},
        {"LeftUpLeg", "LHipJoint", pos("l_hip")},
        {"LeftLeg", "LeftUpLeg", pos("l_knee")},
        {"LeftFoot", "LeftLeg", pos("l_ankle")},
        {"RHipJoint", "Hips", pelvis},
        {"RightUpLeg", "RHipJoint", pos("r_hip")},
        {"RightLeg", "RightUpLeg", pos("r_knee")},
        {"RightFoot", "RightLeg", pos("r_ankle")},
        {"LowerBack", "Hips", 0.5 * (pelvis + chest)},
        {"Spine1", "LowerBack", chest},
        {"Neck", "Spine1", pos("neck")},
        {"Head", "Neck", pos("head")},
        {"LeftShoulder", "Spine1", 0.5 * (chest + pos("l_shoulder"))},
        {"LeftArm", "LeftShoulder", pos("l_shoulder")},
        {"LeftForeArm", "LeftArm", pos("l_elbow")},
        {"LeftHand", "LeftForeArm", pos("l_wrist")},
        {"RightShoulder", "Spine1", 0.5 * (chest + pos("r_shoulder"))},
        {"RightArm", "RightShoulder", pos("r_shoulder")},
        {"RightForeArm", "RightArm", pos("r_elbow")},
        {"RightHand", "RightForeArm", pos("r_wrist")},
    };
    Clip c;
    for (const Def& d : defs) {
        Joint j;
        j.name = d.name;
        j.parent = d.parent ? c.skeleton.find(d.parent) : kNoParent;
        j.offset = d.parent ? d.world - defs[static_cast<std::size_t>(j.parent)].world : d.world;
        j.channels = default_channels(j.parent == kNoParent);
        c.skeleton.joints.push_back(j);
    }
    c.skeleton.validate();
    c.rate = 30.0;
    c.resize(frames);
    for (int f = 0; f < frames; ++f) c.translation(f, 0) += Eigen::Vector3d(0, 0, 0.04 * f);
    return c;
}

// Every role both sides need for joints and knee/elbow flexion.
const std::vector<std::string> kJoints = {"pelvis", "chest",   "neck",    "head",    "l_shoulder", "l_elbow",
                                          "l_wrist", "r_shoulder", "r_elbow", "r_wrist", "l_hip",    "l_knee",
                                          "l_ankle", "r_hip",   "r_knee",  "r_ankle"};

TEST(JointAccuracy, IdenticalJointsGiveZeroErrors) {
    const JointTracks t = synth::joint_tracks(paper15_clip(5), kJoints);
    ASSERT_EQ(t.names, kJoints);
    ASSERT_EQ(t.frames, 5);
    const synth::MotionAccuracy a = synth::compare_joint_tracks(t, t);
    EXPECT_EQ(a.frames, 5);
    EXPECT_DOUBLE_EQ(a.joint_rms_mm, 0.0);
    EXPECT_DOUBLE_EQ(a.knee_rms_deg, 0.0);
    EXPECT_DOUBLE_EQ(a.elbow_rms_deg, 0.0);
    ASSERT_EQ(a.joint_names, kJoints);
    for (double e : a.rms_mm_per_joint) EXPECT_DOUBLE_EQ(e, 0.0);
}

TEST(JointAccuracy, CmuNamedSkeletonInTheSamePoseMatchesPaper15) {
    const JointTracks paper = synth::joint_tracks(paper15_clip(4), kJoints);
    const JointTracks cmu = synth::joint_tracks(cmu_named_clip(4), kJoints);
    ASSERT_EQ(cmu.names, kJoints) << "every role found on the CMU names";
    const synth::MotionAccuracy a = synth::compare_joint_tracks(paper, cmu);
    EXPECT_NEAR(a.joint_rms_mm, 0.0, 1e-9);
    EXPECT_NEAR(a.knee_rms_deg, 0.0, 1e-6);
    EXPECT_NEAR(a.elbow_rms_deg, 0.0, 1e-6);
}

// One knee bent by 30 degrees on every frame, the other straight: knee flexion RMS over both
// knees is sqrt(30^2 / 2); only the ankle moves, by the chord of the shank's swing.
TEST(JointAccuracy, KnownKneeBendGivesItsAngleOnEitherSkeleton) {
    const double bend = 30.0;
    Clip truth = cmu_named_clip(3);
    const int knee = truth.skeleton.find("LeftLeg");
    for (int f = 0; f < truth.frame_count(); ++f)
        truth.rotation(f, knee) = Eigen::Quaterniond(Eigen::AngleAxisd(bend * kDeg, Eigen::Vector3d::UnitX()));
    const Skeleton p = paper15_skeleton();
    const double shank = p.joints[static_cast<std::size_t>(p.find("l_ankle"))].offset.norm();
    const double chord_mm = 1000 * 2 * shank * std::sin(bend * kDeg / 2);

    const synth::MotionAccuracy a =
        synth::compare_joint_tracks(synth::joint_tracks(paper15_clip(3), kJoints), synth::joint_tracks(truth, kJoints));
    EXPECT_NEAR(a.knee_rms_deg, bend / std::sqrt(2.0), 1e-6);
    EXPECT_NEAR(a.elbow_rms_deg, 0.0, 1e-6);
    EXPECT_NEAR(a.joint_rms_mm, chord_mm / std::sqrt(static_cast<double>(kJoints.size())), 1e-6);
    for (std::size_t j = 0; j < a.joint_names.size(); ++j)
        EXPECT_NEAR(a.rms_mm_per_joint[j], a.joint_names[j] == "l_ankle" ? chord_mm : 0.0, 1e-6) << a.joint_names[j];

    // The same bend on the solved side, now paper15: the same figures.
    Clip solved = paper15_clip(3);
    const int l_knee = solved.skeleton.find("l_knee");
    for (int f = 0; f < solved.frame_count(); ++f)
        solved.rotation(f, l_knee) = Eigen::Quaterniond(Eigen::AngleAxisd(bend * kDeg, Eigen::Vector3d::UnitX()));
    const synth::MotionAccuracy b =
        synth::compare_joint_tracks(synth::joint_tracks(solved, kJoints), synth::joint_tracks(cmu_named_clip(3), kJoints));
    EXPECT_NEAR(b.knee_rms_deg, a.knee_rms_deg, 1e-6);
    EXPECT_NEAR(b.joint_rms_mm, a.joint_rms_mm, 1e-6);
}

// Elbow flexion is the angle at the elbow between upper arm and forearm, whichever way the
// forearm swings: 90 degrees on both arms gives 90.
TEST(JointAccuracy, ElbowBendOnBothArms) {
    Clip solved = paper15_clip(2);
    for (const char* elbow : {"l_elbow", "r_elbow"}) {
        const int e = solved.skeleton.find(elbow);
        for (int f = 0; f < solved.frame_count(); ++f)
            solved.rotation(f, e) = Eigen::Quaterniond(Eigen::AngleAxisd(90.0 * kDeg, Eigen::Vector3d::UnitY()));
    }
    const synth::MotionAccuracy a = synth::compare_joint_tracks(synth::joint_tracks(solved, kJoints),
                                                                  synth::joint_tracks(paper15_clip(2), kJoints));
    EXPECT_NEAR(a.elbow_rms_deg, 90.0, 1e-6);
    EXPECT_NEAR(a.knee_rms_deg, 0.0, 1e-6);
}

TEST(JointAccuracy, MissingSamplesAreLeftOutAndAbsentFiguresAreNaN) {
    JointTracks truth = synth::joint_tracks(paper15_clip(3), kJoints);
    JointTracks solved = truth;
    const int ankle = solved.find("l_ankle");
    solved.positions[static_cast<std::size_t>(1) * solved.names.size() + static_cast<std::size_t>(ankle)] =
        Eigen::Vector3d::Constant(std::nan(""));
    const synth::MotionAccuracy a = synth::compare_joint_tracks(solved, truth);
    EXPECT_DOUBLE_EQ(a.joint_rms_mm, 0.0);
    EXPECT_DOUBLE_EQ(a.knee_rms_deg, 0.0);

    // Only the trunk: no limb to bend.
    const std::vector<std::string> trunk = {"pelvis", "chest", "neck", "head"};
    const JointTracks t = synth::joint_tracks(paper15_clip(2), trunk);
    const synth::MotionAccuracy b = synth::compare_joint_tracks(t, t);
    EXPECT_TRUE(std::isnan(b.knee_rms_deg));
    EXPECT_TRUE(std::isnan(b.elbow_rms_deg));

    // Names with no joint are left out; no joint in common is an error.
    EXPECT_EQ(synth::joint_tracks(paper15_clip(1), {"l_knee", "tail"}).names, std::vector<std::string>{"l_knee"});
    EXPECT_THROW(synth::compare_joint_tracks(synth::joint_tracks(paper15_clip(1), {"l_knee"}),
                                              synth::joint_tracks(paper15_clip(1), {"r_knee"})),
                 Error);
}

// A synthetic take's truth for the paper15 joints is where synth put the markers; for a paper15
// motion the comparison gives what comparing the clips by joint name gives.
TEST(JointAccuracy, SynthTruthIsWhereTheMarkersAre) {
    synth::SynthOptions options;
    options.max_seconds = 1.0;
    const synth::SynthPlan plan = synth::plan_synth(builtin_walk(), options);
    const JointTracks truth = synth::truth_joint_tracks(plan);
    ASSERT_EQ(truth.names, plan.truth.names);
    ASSERT_EQ(truth.frames, plan.truth.frame_count());
    for (int f = 0; f < truth.frames; ++f)
        for (int m = 0; m < plan.truth.marker_count(); ++m)
            EXPECT_LT((truth.at(f, m) - plan.truth.at(f, m).cast<double>()).norm(), 1e-5);

    const Clip exact = synth::truth_clip(plan);
    const synth::MotionAccuracy zero = synth::compare_with_synth_truth(exact, plan);
    EXPECT_NEAR(zero.joint_rms_mm, 0.0, 1e-9);
    EXPECT_NEAR(zero.knee_rms_deg, 0.0, 1e-6);
    EXPECT_NEAR(zero.elbow_rms_deg, 0.0, 1e-6);

    // Knees and an elbow off by a frame-varying amount: the same figures as by joint name.
    Clip off = exact;
    for (int f = 0; f < off.frame_count(); ++f)
        for (const char* j : {"l_knee", "r_knee", "l_elbow"}) {
            const int k = off.skeleton.find(j);
            off.rotation(f, k) = off.rotation(f, k) * Eigen::AngleAxisd((5.0 + f) * kDeg, Eigen::Vector3d::UnitX());
        }
    const synth::MotionAccuracy by_role = synth::compare_with_synth_truth(off, plan);
    const synth::MotionAccuracy by_name = synth::compare_motions(off, exact, plan.truth.names);
    EXPECT_GT(by_role.knee_rms_deg, 5.0);
    EXPECT_NEAR(by_role.joint_rms_mm, by_name.joint_rms_mm, 1e-6);
    EXPECT_NEAR(by_role.knee_rms_deg, by_name.knee_rms_deg, 1e-6);
    EXPECT_NEAR(by_role.elbow_rms_deg, by_name.elbow_rms_deg, 1e-6);
}

}  // namespace

// Feet judged in the truth's own stance: a solve that is the truth moves exactly as fast; one
// whose feet slide by a known speed during stance reads that speed; a body lowered by 3 cm
// shows its lowest joint 3 cm lower.
TEST(FootAccuracy, SpeedsInTrueStanceAndLowestJoint) {
    const Clip truth = builtin_walk();
    const auto same = synth::compare_feet(truth, truth);
    ASSERT_EQ(same.size(), 2u);
    for (const auto& foot : same) {
        EXPECT_GT(foot.stance_frames, 10) << foot.foot;
        EXPECT_LT(foot.true_ankle_speed, 0.1) << foot.foot;
        EXPECT_DOUBLE_EQ(foot.solved_ankle_speed, foot.true_ankle_speed) << foot.foot;
        EXPECT_DOUBLE_EQ(foot.solved_toe_speed, foot.true_toe_speed) << foot.foot;
    }
    Clip sliding = truth;  // the whole body drifts sideways at 0.5 m/s: every foot slides
    for (int f = 0; f < sliding.frame_count(); ++f) sliding.translation(f, 0).x() += 0.5 * f / sliding.rate;
    const auto slid = synth::compare_feet(sliding, truth);
    for (const auto& foot : slid) {
        EXPECT_GT(foot.solved_ankle_speed, 0.5 - foot.true_ankle_speed - 1e-9) << foot.foot;
        EXPECT_LT(foot.solved_ankle_speed, 0.5 + foot.true_ankle_speed + 1e-9) << foot.foot;
    }
    Clip lowered = truth;
    for (int f = 0; f < lowered.frame_count(); ++f) lowered.translation(f, 0).y() -= 0.03;
    const synth::FloorAccuracy a = synth::lowest_joint(truth), b = synth::lowest_joint(lowered);
    EXPECT_NEAR(b.lowest_m, a.lowest_m - 0.03, 1e-9);
    EXPECT_EQ(a.joint, b.joint);
    EXPECT_EQ(a.frame, b.frame);
}
