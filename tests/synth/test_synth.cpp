// The synthetic capture agrees with the rig: truth markers project where their balls are drawn,
// the take's files read back as written, the actor stays 4-8 m away.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/io/read.hpp"
#include "huecap/render/body_scene.hpp"
#include "huecap/synth/synth.hpp"
#include "support/test_support.hpp"

namespace {

using namespace huecap;
using namespace huecap::render;
using namespace huecap::synth;

// Centroid of the saturated pixels near `at` whose chromaticity matches `colour`.
bool centroid_of(const cv::Mat& bgr, const Eigen::Vector2d& at, const Colour& colour, Eigen::Vector2d& c) {
    const Eigen::Vector3d want = colour.cast<double>() / colour.cast<double>().sum();
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (int y = std::max(0, int(at.y()) - 14); y <= std::min(bgr.rows - 1, int(at.y()) + 14); ++y)
        for (int x = std::max(0, int(at.x()) - 14); x <= std::min(bgr.cols - 1, int(at.x()) + 14); ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            const Eigen::Vector3d rgb(p[2], p[1], p[0]);
            if (rgb.maxCoeff() - rgb.minCoeff() < 50 || (rgb / rgb.sum() - want).norm() > 0.1) continue;
            sum += Eigen::Vector2d(x, y);
            ++n;
        }
    if (n < 10) return false;
    c = sum / n;
    return true;
}

TEST(Synth, TruthProjectsOntoTheDrawnMarkers) {
    SynthOptions options;
    options.max_seconds = 1.0;
    options.rate = 10.0;
    const SynthPlan plan = plan_synth(builtin_walk(), options);
    ASSERT_EQ(plan.truth.marker_count(), 16);
    ASSERT_EQ(plan.truth.frame_count(), 11);
    SynthRenderer renderer(plan, options);
    const auto colours = marker_display_colours(plan.truth.names);
    int checked = 0;
    double worst = 0;
    for (int i = 0; i < renderer.frame_count(); i += 5) {
        std::vector<MarkerVisibility> lv, rv;
        const SynthFrame frame = renderer.render(i, &lv, &rv);
        for (int m = 0; m < plan.truth.marker_count(); ++m) {
            const Eigen::Vector3d p = plan.truth.at(i, m).cast<double>();
            const StereoProjection proj = project(plan.rig, p);
            ASSERT_TRUE(proj.visible()) << plan.truth.names[m];
            const double depth = plan.rig.world_to_rig(p).z();
            EXPECT_GT(depth, 4.0);
            EXPECT_LT(depth, 8.0);
            // Two markers of one colour may overlap in a view; judge the clear ones.
            for (int side = 0; side < 2; ++side) {
                if ((side ? rv : lv)[m].fraction() < 0.97) continue;
                bool crowded = false;
                for (int k = 0; k < plan.truth.marker_count(); ++k)
                    if (k != m && colours[k] == colours[m] &&
                        ((side ? project(plan.rig, plan.truth.at(i, k).cast<double>()).right
                               : project(plan.rig, plan.truth.at(i, k).cast<double>()).left) -
                         (side ? proj.right : proj.left)).norm() < 30)
                        crowded = true;
                if (crowded) continue;
                Eigen::Vector2d c;
                ASSERT_TRUE(centroid_of(side ? frame.right : frame.left, side ? proj.right : proj.left, colours[m], c))
                    << plan.truth.names[m];
                const double e = (c - (side ? proj.right : proj.left)).norm();
                worst = std::max(worst, e);
                EXPECT_LT(e, 0.5) << plan.truth.names[m] << " frame " << i << " side " << side;
                ++checked;
            }
        }
    }
    EXPECT_GE(checked, 24);
    std::cout << "synth: " << checked << " marker images, worst centroid offset " << worst << " px\n";
}

TEST(Synth, TakeFilesReadBackAsWritten) {
    const auto dir = huecap::test::scratch_dir("synth_take");
    SynthOptions options;
    options.max_seconds = 0.5;
    options.rate = 10.0;
    options.quality.supersample = 1;
    options.noise_sigma = 2.0;
    options.clutter = true;
    const SynthPlan plan = plan_synth(builtin_squat(), options);
    SynthOutput output;
    output.video = false;
    const SynthSummary s = write_synth_take(plan, options, output, dir);
    EXPECT_EQ(s.frames, 6);
    EXPECT_GT(s.visible_fraction, 0.5);
    for (const char* f : {"rig.json", "truth_markers.trc", "truth.bvh", "truth_visibility.csv", "left/000006.png",
                          "right/000001.png"})
        EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    const cv::Mat left = cv::imread((dir / "left/000001.png").string());
    EXPECT_EQ(left.cols, 640);
    EXPECT_EQ(left.rows, 480);
    const StereoRig rig = load_rig(dir / "rig.json");
    EXPECT_LT((rig.pose.rotation - plan.rig.pose.rotation).norm(), 1e-12);
    const MarkerSequence truth = read_markers(dir / "truth_markers.trc");
    ASSERT_EQ(truth.frame_count(), 6);
    ASSERT_EQ(truth.marker_count(), 16);
    for (int f = 0; f < 6; ++f)
        for (int m = 0; m < 16; ++m)
            EXPECT_LT((truth.at(f, truth.find(plan.truth.names[m])) - plan.truth.at(f, m)).norm(), 1e-5);
    const Clip bvh = read_motion(dir / "truth.bvh");
    ASSERT_EQ(bvh.frame_count(), 6);
    const auto p = world_positions(bvh, 5);
    EXPECT_LT((p[bvh.skeleton.find("l_knee")].cast<float>() - plan.truth.at(5, plan.truth.find("l_knee"))).norm(), 1e-4);
    std::ifstream csv(dir / "truth_visibility.csv");
    int lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 1 + 6 * 16);
}

TEST(Synth, CmuMotionMapsOntoPaper15AtBodyHeight) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    SynthOptions options;
    options.max_seconds = 2.0;
    const SynthPlan plan = plan_synth(read_motion(bvh), options);
    EXPECT_EQ(plan.truth.frame_count(), 61);  // 120 Hz source picked every 4th frame
    EXPECT_NEAR(plan.motion.skeleton.rest_height(), 1.75, 1e-9);
    const int head = plan.truth.find("head"), ankle = plan.truth.find("l_ankle"), knee = plan.truth.find("l_knee");
    const float stature = plan.truth.at(0, head).y() - plan.truth.at(0, ankle).y();
    EXPECT_GT(stature, 1.2f);
    EXPECT_LT(stature, 1.7f);
    EXPECT_GT(plan.truth.at(0, knee).y(), 0.3f);
    EXPECT_LT(plan.truth.at(0, knee).y(), 0.7f);
}

}  // namespace
