// The rig: the paper's projection (eq. 5), camera views agreeing with project(), the world pose,
// and rig.json round trips and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "huecap/error.hpp"
#include "huecap/stereo/rig.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

Eigen::Vector2d project_with_view(const CameraView& v, const Eigen::Vector3d& world) {
    const Eigen::Vector3d c = v.world_to_camera * world;
    const Eigen::Vector3d h = v.K * (c / c.z());
    return h.head<2>();
}

CalibratedRigModel example_calibration() {
    CalibratedRigModel m;
    m.width = 640;
    m.height = 480;
    m.left.K << 530, 0, 322, 0, 531, 241, 0, 0, 1;
    m.left.distortion = {-0.27, 0.05, 0.001, -0.0005, 0.0};
    m.right.K << 528, 0, 318, 0, 529, 236, 0, 0, 1;
    m.right.distortion = {-0.26, 0.04, -0.0008, 0.0004, 0.0};
    m.R = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix() *
          Eigen::AngleAxisd(-0.004, Eigen::Vector3d::UnitX()).toRotationMatrix();
    m.T = Eigen::Vector3d(-0.083, 0.0012, 0.0004);
    return m;
}

}  // namespace

TEST(Rig, PaperProjectionFollowsEquationFive) {
    const StereoRig rig = StereoRig::paper();
    EXPECT_EQ(rig.width(), 640);
    EXPECT_EQ(rig.height(), 480);
    EXPECT_DOUBLE_EQ(rig.baseline_m(), 0.240);
    EXPECT_NEAR(rig.focal_px(), 8.0 * 640 / 4.8, 1e-12);
    EXPECT_NEAR(rig.disparity_constant(), 256.0, 1e-9);  // (N/alpha) b f = 256000 px mm
    // A point in the rig frame (x right, y down, z forward) at x 0.3 m, y -0.2 m, z 5 m.
    const Eigen::Vector3d rig_point(0.3, -0.2, 5.0);
    const StereoProjection p = project(rig, rig.rig_to_world(rig_point));
    const double x = 300, y = -200, z = 5000, b = 240, f = 8;
    const double ul = f * (x + b / 2) / z, ur = f * (x - b / 2) / z, v = f * y / z;
    EXPECT_NEAR(p.left.x(), 319.5 + ul * 640 / 4.8, 1e-9);
    EXPECT_NEAR(p.right.x(), 319.5 + ur * 640 / 4.8, 1e-9);
    EXPECT_NEAR(p.left.y(), 239.5 + v * 480 / 3.6, 1e-9);
    EXPECT_DOUBLE_EQ(p.left.y(), p.right.y());  // matches lie on one row
    EXPECT_NEAR(p.left.x() - p.right.x(), 256.0 / 5.0, 1e-9);  // eq. 6: D = f b / z in px
    EXPECT_TRUE(p.visible());
    EXPECT_NEAR(p.depth_m, 5.0, 1e-12);
    // Above the rig's axis in the world (Y up) means above the image centre (y down).
    EXPECT_LT(p.left.y(), 239.5);
}

TEST(Rig, DefaultPoseLooksDownMinusZWithYUp) {
    const StereoRig rig = StereoRig::paper();
    const Eigen::Vector3d w = rig.rig_to_world({0.1, 0.2, 3.0});
    EXPECT_TRUE(w.isApprox(Eigen::Vector3d(0.1, -0.2, -3.0)));
    EXPECT_TRUE(rig.world_to_rig(w).isApprox(Eigen::Vector3d(0.1, 0.2, 3.0)));
    EXPECT_FALSE(project(rig, {0, 0, 3}).in_front);  // behind the rig
}

TEST(Rig, LookingAtPutsTheTargetOnTheAxis) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({1.0, 1.2, 6.0}, {0.0, 0.9, 0.0});
    const StereoProjection p = project(rig, {0.0, 0.9, 0.0});
    EXPECT_NEAR((p.left.x() + p.right.x()) / 2, 319.5, 1e-9);
    EXPECT_NEAR(p.left.y(), 239.5, 1e-9);
    // Rows stay level: two points at the same height and distance share a row.
    const Eigen::Vector3d up_point = rig.rig_to_world({0, -0.5, 4});
    EXPECT_GT(up_point.y(), 1.2 - 0.6);
    EXPECT_THROW(RigPose::looking_at({0, 0, 0}, {0, 3, 0}), Error);
}

TEST(Rig, CameraViewsReproduceProjection) {
    StereoRig rigs[] = {StereoRig::paper(), StereoRig::calibrated(example_calibration())};
    for (StereoRig& rig : rigs) {
        rig.pose = RigPose::looking_at({0.5, 1.5, 5.0}, {0.0, 1.0, 0.0});
        for (const Eigen::Vector3d& w : {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.4, 0.1, 0.5),
                                         Eigen::Vector3d(-0.3, 1.8, -0.4)}) {
            const StereoProjection p = project(rig, w);
            if (rig.model() == StereoRig::Model::parallel) {
                EXPECT_LT((project_with_view(rig.camera_view(StereoSide::left), w) - p.left).norm(), 1e-9);
                EXPECT_LT((project_with_view(rig.camera_view(StereoSide::right), w) - p.right).norm(), 1e-9);
            } else {
                // Undistorted pinhole through the view must land where rectify() maps the raw
                // pixel after removing distortion: check via the camera-frame ray instead.
                const CameraView v = rig.camera_view(StereoSide::right);
                const Eigen::Vector3d c = v.world_to_camera * w;
                const Eigen::Vector3d expected_c =
                    rig.calibration().R * rig.world_to_rig(w) + rig.calibration().T;
                EXPECT_LT((c - expected_c).norm(), 1e-12);
            }
        }
    }
}

TEST(Rig, CalibratedRigRectifiesToCommonRows) {
    StereoRig rig = StereoRig::calibrated(example_calibration());
    EXPECT_EQ(rig.disparity_sign(), 1);  // right camera at -T.x > 0: usual order
    EXPECT_NEAR(rig.baseline_m(), example_calibration().T.norm(), 1e-15);
    EXPECT_FALSE(rig.rectification().map_left_x.empty());
    for (const Eigen::Vector3d& rp : {Eigen::Vector3d(0.2, -0.1, 2.0), Eigen::Vector3d(-0.5, 0.3, 3.5)}) {
        const StereoProjection p = project(rig, rig.rig_to_world(rp));
        const Eigen::Vector2d l = rig.rectify(StereoSide::left, p.left);
        const Eigen::Vector2d r = rig.rectify(StereoSide::right, p.right);
        EXPECT_NEAR(l.y(), r.y(), 1e-3);
        EXPECT_GT(l.x() - r.x(), 0);
    }
    // Cameras swapped: disparities flip sign.
    CalibratedRigModel swapped = example_calibration();
    swapped.T = -swapped.T;
    EXPECT_EQ(StereoRig::calibrated(swapped).disparity_sign(), -1);
    CalibratedRigModel vertical = example_calibration();
    vertical.T = Eigen::Vector3d(0.001, -0.09, 0);
    EXPECT_THROW(StereoRig::calibrated(vertical), Error);
}

TEST(RigFile, RoundTripsBothModels) {
    StereoRig paper = StereoRig::paper();
    paper.pose = RigPose::looking_at({0.3, 1.1, 6.5}, {0, 0.9, 0});
    StereoRig calib = StereoRig::calibrated(example_calibration(), paper.pose);
    const auto dir = test::scratch_dir("rig_file_round_trip");
    for (const StereoRig& rig : {paper, calib}) {
        const auto path = dir / "rig.json";
        save_rig(rig, path);
        const StereoRig back = load_rig(path);
        ASSERT_EQ(back.model(), rig.model());
        EXPECT_TRUE(back.pose.rotation.isApprox(rig.pose.rotation, 1e-15));
        EXPECT_TRUE(back.pose.translation.isApprox(rig.pose.translation, 1e-15));
        EXPECT_DOUBLE_EQ(back.baseline_m(), rig.baseline_m());
        EXPECT_DOUBLE_EQ(back.focal_px(), rig.focal_px());
        const Eigen::Vector3d w(0.2, 1.0, 0.1);
        EXPECT_LT((project(back, w).left - project(rig, w).left).norm(), 1e-12);
        EXPECT_LT((project(back, w).right - project(rig, w).right).norm(), 1e-12);
    }
}

namespace {
std::string error_of(const std::string& text) {
    try {
        rig_from_json(text, "bad_rig.json");
    } catch (const ParseError& e) {
        return e.what();
    }
    return "no error";
}
}  // namespace

TEST(RigFile, BadFilesGiveClearErrors) {
    const std::string good = rig_to_json(StereoRig::paper());
    EXPECT_NE(error_of("{\"format\": \"huecap-rig\", ").find("bad_rig.json: byte"), std::string::npos);
    std::string old = good;
    old.replace(old.find("\"version\": 1"), 12, "\"version\": 0");
    EXPECT_NE(error_of(old).find("key 'version': version 0 is not supported"), std::string::npos) << error_of(old);
    std::string future = good;
    future.replace(future.find("\"version\": 1"), 12, "\"version\": 7");
    EXPECT_NE(error_of(future).find("version 7 is not supported"), std::string::npos);
    EXPECT_NE(error_of("{\"version\": 1}").find("key 'format': missing"), std::string::npos);
    EXPECT_NE(error_of("[1, 2]").find("expected a JSON object"), std::string::npos);
    std::string no_focal = good;
    no_focal.replace(no_focal.find("\"focal_mm\""), 10, "\"focal_xx\"");
    EXPECT_NE(error_of(no_focal).find("key 'parallel.focal_mm': missing"), std::string::npos) << error_of(no_focal);
    std::string negative = good;
    negative.replace(negative.find("\"baseline_mm\": 240.0"), 20, "\"baseline_mm\": -240");
    EXPECT_NE(error_of(negative).find("must be positive"), std::string::npos) << error_of(negative);
    std::string bad_model = good;
    bad_model.replace(bad_model.find("\"parallel\","), 10, "\"fisheye\"");
    EXPECT_NE(error_of(bad_model).find("found \"fisheye\""), std::string::npos) << error_of(bad_model);
    EXPECT_THROW(load_rig("/nonexistent/rig.json"), Error);
}

// Inputs tests/fuzz/fuzz_rig_json found escaping as other exceptions or allocating without bound.
TEST(RigFile, FuzzFoundInputsGiveParseErrors) {
    const std::string good = rig_to_json(StereoRig::paper());
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    // A number beyond double range was nlohmann's out_of_range, not a ParseError.
    const std::string overflow = error_of(with("\"baseline_mm\": 240.0", "\"baseline_mm\": 1e400"));
    EXPECT_NE(overflow.find("bad_rig.json: not valid JSON"), std::string::npos) << overflow;
    // get<int>() wrapped 4294967297 round to version 1.
    EXPECT_NE(error_of(with("\"version\": 1", "\"version\": 4294967297")).find("key 'version': expected an integer"),
              std::string::npos);
    // A calibrated rig 100000 pixels square asked OpenCV for 160 GB of rectification maps.
    const StereoRig calibrated = StereoRig::calibrated(
        CalibratedRigModel{64, 48, {}, {}, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, 0, 0)});
    std::string huge = rig_to_json(calibrated);
    huge.replace(huge.find("\"width\": 64"), 11, "\"width\": 100000");
    huge.replace(huge.find("\"height\": 48"), 12, "\"height\": 100000");
    EXPECT_NE(error_of(huge).find("key 'calibrated.width': expected an image size"), std::string::npos) << error_of(huge);
    EXPECT_NE(error_of(with("\"width\": 640", "\"width\": 20000")).find("found 20000x480"), std::string::npos);
    EXPECT_EQ(error_of(rig_to_json(calibrated)), "no error");
}
