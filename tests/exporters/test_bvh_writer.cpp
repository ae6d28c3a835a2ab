// BVH writer: written files read back to the same world joint positions, whatever channel
// orders the joints ask for; units, default layouts, moving translations, continuous angles;
// and refusals that leave no file behind.
#include <cmath>
#include <regex>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "support/test_support.hpp"

namespace {

using huecap::Channel;
using huecap::Clip;

constexpr const char* kCmu = "bvh/cmu_131_01.bvh";

// Largest distance between the two clips' world joint positions over all frames.
double max_position_error(const Clip& a, const Clip& b) {
    EXPECT_EQ(a.frame_count(), b.frame_count());
    EXPECT_EQ(a.joint_count(), b.joint_count());
    double worst = 0;
    for (int f = 0; f < std::min(a.frame_count(), b.frame_count()); ++f) {
        const auto pa = huecap::world_positions(a, f);
        const auto pb = huecap::world_positions(b, f);
        for (std::size_t j = 0; j < pa.size(); ++j) worst = std::max(worst, (pa[j] - pb[j]).norm());
    }
    return worst;
}

huecap::RotationOrder order_number(int k) {
    using huecap::Axis;
    static const huecap::RotationOrder orders[] = {
        {Axis::X, Axis::Y, Axis::Z}, {Axis::X, Axis::Z, Axis::Y}, {Axis::Y, Axis::X, Axis::Z},
        {Axis::Y, Axis::Z, Axis::X}, {Axis::Z, Axis::X, Axis::Y}, {Axis::Z, Axis::Y, Axis::X}};
    return orders[k % 6];
}

TEST(BvhWriter, CmuRoundTripKeepsWorldPositionsAndChannelOrders) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const Clip source = huecap::read_bvh(path);
    const double height = source.skeleton.rest_height();
    const auto dir = huecap::test::scratch_dir("bvh_round_trip");
    huecap::write_bvh(source, dir / "cmu.bvh");
    const Clip back = huecap::read_bvh(dir / "cmu.bvh");
    EXPECT_DOUBLE_EQ(back.rate, 120.0);
    const double error = max_position_error(source, back);
    EXPECT_LT(error, 1e-5 * height) << "height " << height;
    std::cout << "[ figures  ] CMU 131_01 BVH round trip: worst joint error " << error / height
              << " of the body height over " << source.frame_count() << " frames\n";
    for (int j = 0; j < source.joint_count(); ++j) {
        EXPECT_EQ(back.skeleton.joints[j].name, source.skeleton.joints[j].name);
        EXPECT_EQ(back.skeleton.joints[j].channels, source.skeleton.joints[j].channels) << j;
        EXPECT_EQ(back.skeleton.joints[j].end_site.has_value(), source.skeleton.joints[j].end_site.has_value());
    }
}

TEST(BvhWriter, EveryRotationOrderRoundTrips) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const Clip source = huecap::read_bvh(path);
    const double height = source.skeleton.rest_height();
    // All joints in one order, for each of the six; then a mixture, joint j in order j mod 6.
    for (int variant = 0; variant <= 6; ++variant) {
        SCOPED_TRACE(variant);
        Clip reordered = source;
        for (int j = 0; j < reordered.joint_count(); ++j)
            reordered.skeleton.joints[j].channels =
                huecap::default_channels(j == 0, order_number(variant == 6 ? j : variant));
        const Clip back = huecap::parse_bvh(huecap::bvh_to_string(reordered), "reordered.bvh");
        for (int j = 0; j < back.joint_count(); ++j)
            ASSERT_EQ(back.skeleton.joints[j].channels, reordered.skeleton.joints[j].channels);
        const double error = max_position_error(source, back);
        EXPECT_LT(error, 1e-5 * height);
        std::cout << "[ figures  ] CMU 131_01 written with " << (variant == 6 ? std::string("mixed") : huecap::order_name(order_number(variant)))
                  << " orders: worst joint error " << error / height << " of the body height\n";
    }
}

TEST(BvhWriter, UnitsScaleEveryLength) {
    HUECAP_REQUIRE_DATA(path, kCmu);
    const Clip metres = huecap::read_bvh(path, {0.0254 / 0.45});
    for (const auto& [unit, per_metre] : {std::pair{huecap::LengthUnit::Centimetre, 100.0}, {huecap::LengthUnit::Millimetre, 1000.0}}) {
        const std::string text = huecap::bvh_to_string(metres, {unit});
        const Clip back = huecap::parse_bvh(text, "units.bvh", {1.0 / per_metre});
        EXPECT_LT(max_position_error(metres, back), 1e-6);
        const Clip raw = huecap::parse_bvh(text, "units.bvh");
        EXPECT_NEAR(raw.skeleton.rest_height(), metres.skeleton.rest_height() * per_metre, 1e-6 * per_metre);
    }
    EXPECT_EQ(huecap::parse_length_unit("cm"), huecap::LengthUnit::Centimetre);
    EXPECT_THROW(huecap::parse_length_unit("inch"), huecap::Error);
    EXPECT_EQ(huecap::metres_to(huecap::LengthUnit::Millimetre), 1000.0);
}

// A clip as the solver makes it: no channel lists, metres.
Clip solver_like_clip() {
    Clip clip;
    huecap::Joint root;
    root.name = "pelvis";
    huecap::Joint spine;
    spine.name = "spine";
    spine.parent = 0;
    spine.offset = {0, 0.3, 0};
    huecap::Joint head;
    head.name = "head";
    head.parent = 1;
    head.offset = {0, 0.4, 0.05};
    head.end_site = Eigen::Vector3d(0, 0.2, 0);
    huecap::Joint arm;
    arm.name = "arm";
    arm.parent = 1;
    arm.offset = {0.2, 0.25, 0};
    clip.skeleton.joints = {root, spine, head, arm};
    clip.rate = 30;
    clip.resize(90);
    for (int f = 0; f < 90; ++f) {
        const double t = f / 30.0;
        clip.translation(f, 0) = {0.5 * t, 0.95, 0};
        // Two full turns about Y: the written angles must not jump by 360 between frames.
        clip.rotation(f, 0) = Eigen::AngleAxisd(4 * M_PI * f / 89.0, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
        clip.rotation(f, 1) = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * std::sin(t), Eigen::Vector3d(1, 0, 1).normalized()));
        clip.rotation(f, 2) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
        clip.rotation(f, 3) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2 * std::sin(t), Eigen::Vector3d::UnitX()));
    }
    clip.translation(45, 3) = {0.25, 0.25, 0};  // the arm's translation moves once
    return clip;
}

TEST(BvhWriter, DefaultLayoutsMovingTranslationsAndContinuousAngles) {
    const Clip clip = solver_like_clip();
    const std::string text = huecap::bvh_to_string(clip);
    EXPECT_NE(text.find("ROOT pelvis"), std::string::npos);
    EXPECT_NE(text.find("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT spine"), std::string::npos) << text.substr(0, 400);
    EXPECT_NE(text.find("JOINT spine\n\t{\n\t\tOFFSET 0 0.3 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation"), std::string::npos);
    // The arm moves: it gets position channels so the motion is kept.
    EXPECT_NE(text.find("JOINT arm\n\t\t{\n\t\t\tOFFSET 0.2 0.25 0\n\t\t\tCHANNELS 6 Xposition"), std::string::npos);
    EXPECT_NE(text.find("End Site\n\t\t\t{\n\t\t\t\tOFFSET 0 0.2 0"), std::string::npos);
    EXPECT_NE(text.find("Frames: 90\nFrame Time: 0.0333333333\n"), std::string::npos);

    const Clip back = huecap::parse_bvh(text, "solver.bvh");
    EXPECT_DOUBLE_EQ(back.rate, 30.0);
    EXPECT_LT(max_position_error(clip, back), 1e-7);
    // End site positions too.
    std::vector<Eigen::Isometry3d> a, b;
    huecap::world_transforms(clip, 30, a);
    huecap::world_transforms(back, 30, b);
    EXPECT_LT((a[2] * *clip.skeleton.joints[2].end_site - b[2] * *back.skeleton.joints[2].end_site).norm(), 1e-7);

    // Root yaw: values change smoothly frame to frame (no 360-degree wraps).
    const std::size_t motion = text.find("Frame Time:");
    std::istringstream lines(text.substr(text.find('\n', motion) + 1));
    std::string line;
    double previous_yaw = 0;
    for (int f = 0; std::getline(lines, line); ++f) {
        std::istringstream values(line);
        double v[6];
        for (double& x : v) values >> x;
        const double yaw = v[5];  // Zrotation Xrotation Yrotation: Y last
        if (f > 0) {
            EXPECT_LT(std::abs(yaw - previous_yaw), 20.0) << "frame " << f;
        }
        previous_yaw = yaw;
    }
    EXPECT_GT(std::abs(previous_yaw), 700.0);  // two turns, unwrapped
}

TEST(BvhWriter, RefusesBadClipsAndLeavesNoFile) {
    const auto dir = huecap::test::scratch_dir("bvh_refusals");
    Clip no_rate = solver_like_clip();
    no_rate.rate = 0;
    EXPECT_THROW(huecap::write_bvh(no_rate, dir / "a.bvh"), huecap::Error);
    Clip not_finite = solver_like_clip();
    not_finite.translation(3, 0).x() = NAN;
    EXPECT_THROW(huecap::write_bvh(not_finite, dir / "b.bvh"), huecap::Error);
    Clip short_clip = solver_like_clip();
    short_clip.rotations.pop_back();
    EXPECT_THROW(huecap::write_bvh(short_clip, dir / "c.bvh"), huecap::Error);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    // An existing file is left as it was when a write fails.
    huecap::write_file_atomically(dir / "keep.bvh", "old");
    EXPECT_THROW(huecap::write_bvh(no_rate, dir / "keep.bvh"), huecap::Error);
    EXPECT_EQ(huecap::read_file(dir / "keep.bvh"), "old");
}

}  // namespace
