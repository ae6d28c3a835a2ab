// The link table: same-colour ambiguity resolved by a global assignment, the rig's
// geometric constraints, and the paper's greedy variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "huecap/stereo/link.hpp"

using namespace huecap;

namespace {

Blob blob(double x, double y, int cls) {
    Blob b;
    b.centre = {x, y};
    b.colour_class = cls;
    b.area = 40;
    b.confidence = 1;
    return b;
}

std::vector<std::pair<int, int>> pairs_of(const std::vector<StereoLink>& links) {
    std::vector<std::pair<int, int>> out;
    for (const StereoLink& l : links) out.emplace_back(l.left, l.right);
    return out;
}

}  // namespace

TEST(Link, AmbiguousSameColourPairsResolvedGlobally) {
    const StereoRig rig = StereoRig::paper();
    // Two red markers on one row at about 6 m (disparity about 42.7 px): left at 300 and 340,
    // right at 257 and 297. Greedy nearest takes left 0 -> right 1 (3 px away, disparity 3 px,
    // a point 85 m away) and then left 1 -> right 0 (disparity 83 px).
    const std::vector<Blob> left = {blob(300, 200, 0), blob(340, 200.4, 0)};
    const std::vector<Blob> right = {blob(257, 200.2, 0), blob(297, 200.3, 0)};
    const auto optimal = link_blobs(rig, left, right);
    EXPECT_EQ(pairs_of(optimal), (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
    for (const StereoLink& l : optimal) EXPECT_NEAR(l.point.rig.z(), 256.0 / 43.0, 0.05);

    LinkOptions greedy;
    greedy.method = LinkMethod::paper_greedy;
    EXPECT_EQ(pairs_of(link_blobs(rig, left, right, greedy)),
              (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}));
}

TEST(Link, WrongSignDisparitiesAndRowMismatchesAreRejected) {
    const StereoRig rig = StereoRig::paper();
    // Right blob to the right of the left one: a point behind the cameras.
    EXPECT_TRUE(link_blobs(rig, {blob(300, 100, 2)}, {blob(340, 100, 2)}).empty());
    // Rows 3 px apart with the default 2 px tolerance.
    EXPECT_TRUE(link_blobs(rig, {blob(300, 100, 2)}, {blob(260, 103, 2)}).empty());
    LinkOptions loose;
    loose.row_tolerance_px = 4;
    EXPECT_EQ(link_blobs(rig, {blob(300, 100, 2)}, {blob(260, 103, 2)}, loose).size(), 1u);
    // Disparity gate from the expected depth range.
    LinkOptions far_only;
    far_only.max_disparity_px = 30;
    EXPECT_TRUE(link_blobs(rig, {blob(300, 100, 2)}, {blob(260, 100, 2)}, far_only).empty());
    // Never across colour classes; unclassified blobs are ignored.
    EXPECT_TRUE(link_blobs(rig, {blob(300, 100, 1)}, {blob(260, 100, 2)}).empty());
    EXPECT_TRUE(link_blobs(rig, {blob(300, 100, -1)}, {blob(260, 100, -1)}).empty());
}

TEST(Link, OneToOneWhenCountsDiffer) {
    const StereoRig rig = StereoRig::paper();
    // Three left blobs, two right: one left stays unpaired, no right used twice.
    const std::vector<Blob> left = {blob(200, 150, 0), blob(260, 150.5, 0), blob(330, 149.8, 0)};
    const std::vector<Blob> right = {blob(158, 150.2, 0), blob(288, 150, 0)};
    const auto links = link_blobs(rig, left, right);
    EXPECT_EQ(pairs_of(links), (std::vector<std::pair<int, int>>{{0, 0}, {2, 1}}));
}

TEST(Link, RecoversAProjectedMarkerCloud) {
    // Sixteen markers of six colours on an actor 5-7 m away, blobs shuffled: every link must
    // triangulate back to its own marker.
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0.0, 1.0, 6.0}, {0, 0.9, 0});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(-0.4, 0.4), y(0.1, 1.7), z(-0.3, 0.3);
    std::vector<Eigen::Vector3d> truth;
    std::vector<Blob> left, right;
    for (int k = 0; k < 16; ++k) {
        const Eigen::Vector3d w(x(rng), y(rng), z(rng));
        const StereoProjection p = project(rig, w);
        truth.push_back(w);
        left.push_back(blob(p.left.x(), p.left.y(), k % 6));
        right.push_back(blob(p.right.x(), p.right.y(), k % 6));
    }
    std::vector<int> perm(16);
    for (int k = 0; k < 16; ++k) perm[static_cast<std::size_t>(k)] = k;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Blob> right_shuffled;
    for (int k : perm) right_shuffled.push_back(right[static_cast<std::size_t>(k)]);
    const auto links = link_blobs(rig, left, right_shuffled);
    int correct = 0;
    for (const StereoLink& l : links)
        if (perm[static_cast<std::size_t>(l.right)] == l.left &&
            (l.point.world - truth[static_cast<std::size_t>(l.left)]).norm() < 1e-9)
            ++correct;
    // Two same-colour markers could share a row by chance; with this seed none do.
    EXPECT_EQ(correct, 16);
}

TEST(Link, CalibratedRigWithDistortionRectifiesBeforeMatching) {
    // A wide lens (strong barrel distortion): raw rows of one marker differ by several pixels
    // near the corners, so matching must happen on rectified rows.
    CalibratedRigModel m;
    m.width = 640;
    m.height = 480;
    m.left.K << 530, 0, 320, 0, 530, 240, 0, 0, 1;
    m.left.distortion = {-0.30, 0.10, 0.0, 0.0, 0.0};
    m.right.K << 535, 0, 322, 0, 534, 244, 0, 0, 1;
    m.right.distortion = {-0.28, 0.09, 0.0, 0.0, 0.0};
    m.R = Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
    m.T = Eigen::Vector3d(-0.12, 0.004, 0.002);
    StereoRig rig = StereoRig::calibrated(m, RigPose::looking_at({0, 1.0, 3.2}, {0, 0.9, 0}));
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> x(-0.9, 0.9), y(0.0, 1.8), z(-0.4, 0.4);
    std::vector<Eigen::Vector3d> truth;
    std::vector<Blob> left, right;
    double worst_raw_rows = 0;
    while (truth.size() < 12) {
        const Eigen::Vector3d w(x(rng), y(rng), z(rng));
        const StereoProjection p = project(rig, w);
        if (!p.visible()) continue;
        worst_raw_rows = std::max(worst_raw_rows, std::abs(p.left.y() - p.right.y()));
        const int cls = static_cast<int>(truth.size() % 3);
        truth.push_back(w);
        left.push_back(blob(p.left.x(), p.left.y(), cls));
        right.push_back(blob(p.right.x(), p.right.y(), cls));
    }
    EXPECT_GT(worst_raw_rows, 2.0);  // raw rows alone would not do
    std::reverse(right.begin(), right.end());
    const auto links = link_blobs(rig, left, right);
    ASSERT_EQ(links.size(), 12u);
    for (const StereoLink& l : links) {
        EXPECT_EQ(l.right, 11 - l.left);
        EXPECT_LT((l.point.world - truth[static_cast<std::size_t>(l.left)]).norm(), 1e-4);
        EXPECT_LT(std::abs(l.point.row_mismatch_px), 0.01);
    }
}
