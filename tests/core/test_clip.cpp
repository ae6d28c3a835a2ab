#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "huecap/clip.hpp"
#include "huecap/error.hpp"
#include "huecap/marker_sequence.hpp"

using namespace huecap;

namespace {
Skeleton arm() {
    Skeleton s;
    s.joints.push_back({"root", kNoParent, {0, 1, 0}, default_channels(true), std::nullopt});
    s.joints.push_back({"elbow", 0, {0.3, 0, 0}, default_channels(false), std::nullopt});
    s.joints.push_back({"wrist", 1, {0.25, 0, 0}, default_channels(false), Eigen::Vector3d(0.1, 0, 0)});
    return s;
}
}  // namespace

TEST(Skeleton, ValidateRejectsBadOrderAndNames) {
    Skeleton s = arm();
    EXPECT_NO_THROW(s.validate());
    s.joints[2].parent = 2;
    EXPECT_THROW(s.validate(), Error);
    s = arm();
    s.joints[2].name = "elbow";
    EXPECT_THROW(s.validate(), Error);
}

TEST(Skeleton, RestPositionsAndHeight) {
    Skeleton s = arm();
    s.joints[1].offset = {0, 0.3, 0};
    const auto p = s.rest_positions();
    EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(0.25, 1.3, 0)));
    EXPECT_NEAR(s.rest_height(), 0.3, 1e-12);
    EXPECT_EQ(s.children(0), std::vector<int>{1});
}

TEST(Clip, ForwardKinematicsComposesParentRotations) {
    Clip clip;
    clip.skeleton = arm();
    clip.rate = 30;
    clip.resize(2);
    clip.translation(1, 0) = {1, 2, 3};
    clip.rotation(1, 0) = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());  // +X -> -Z
    clip.rotation(1, 1) = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());  // then +X -> +Y
    const auto rest = world_positions(clip, 0);
    EXPECT_TRUE(rest[2].isApprox(Eigen::Vector3d(0.55, 1, 0)));
    const auto p = world_positions(clip, 1);
    EXPECT_TRUE(p[1].isApprox(Eigen::Vector3d(1, 2, 2.7), 1e-12));
    EXPECT_TRUE(p[2].isApprox(Eigen::Vector3d(1, 2.25, 2.7), 1e-12));
    EXPECT_EQ(clip.frame_count(), 2);
}

TEST(Clip, ValidateNamesWhatAWriterCannotStore) {
    Clip clip;
    clip.skeleton = arm();
    clip.rate = 30;
    clip.resize(4);
    EXPECT_NO_THROW(clip.validate());
    auto message = [](const Clip& c) {
        try {
            c.validate();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    Clip bad = clip;
    bad.rotation(2, 1).coeffs()(0) = std::nan("");
    EXPECT_NE(message(bad).find("frame 2, joint elbow"), std::string::npos) << message(bad);
    bad = clip;
    bad.translation(3, 2).z() = INFINITY;
    EXPECT_NE(message(bad).find("frame 3, joint wrist"), std::string::npos) << message(bad);
    bad = clip;
    bad.rotation(0, 0).coeffs().setZero();
    EXPECT_NE(message(bad).find("frame 0, joint root"), std::string::npos) << message(bad);
    bad = clip;
    bad.translations.pop_back();
    EXPECT_NE(message(bad).find("translations"), std::string::npos) << message(bad);
    bad = clip;
    bad.rotations.pop_back();
    bad.translations.pop_back();
    EXPECT_NE(message(bad).find("frames x joints"), std::string::npos) << message(bad);
    for (double rate : {0.0, -30.0, std::nan("")}) {
        bad = clip;
        bad.rate = rate;
        EXPECT_NE(message(bad).find("frame rate"), std::string::npos) << rate;
    }
    bad = clip;
    bad.skeleton.joints[2].parent = 2;
    EXPECT_NE(message(bad).find("depth-first"), std::string::npos) << message(bad);
    // A rest pose without frames needs no rate.
    Clip rest = clip;
    rest.rate = 0;
    rest.resize(0);
    EXPECT_NO_THROW(rest.validate());
}

TEST(MarkerSequence, MissingIsNaNNotZero) {
    MarkerSequence m;
    m.names = {"A", "B"};
    m.resize(3);
    EXPECT_EQ(m.frame_count(), 3);
    EXPECT_TRUE(m.is_missing(2, 1));
    m.at(1, 1) = {0, 0, 0};
    EXPECT_FALSE(m.is_missing(1, 1));
    EXPECT_EQ(m.missing_count(1), 2);
    EXPECT_EQ(m.find("B"), 1);
    EXPECT_EQ(m.find("C"), -1);
}
