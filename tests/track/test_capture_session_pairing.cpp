// The capture session's two-view pairing on soft, blurred balls: one view recovers a disc from
// an outline that only looks partly hidden (a blurred or shaded edge), the other keeps the
// centroid. When both views see as much of the ball as each other, the link is triangulated
// from the two visible centroids and kept; when one view sees clearly less, the radius test
// still drops a link whose recovered radii disagree.
#include <gtest/gtest.h>

#include <random>

#include "huecap/stereo/triangulate.hpp"
#include "huecap/track/capture_session.hpp"
#include "synthetic_walk.hpp"

using namespace huecap;
using namespace huecap::test;

namespace {

struct PairingFigures {
    long links = 0, kept = 0;
    double depth_rms_m = 0.0;     // kept points against the truth, along the rig's axis
    double worst_depth_m = 0.0;
};

// Frames of the walk as blobs. In every frame each marker's left blob has its centre from a
// wrong disc fit (`disc_shift_px` off to the side, radius `disc_radius_ratio` times the
// centroid's) while its visible centroid sits `bias_px` off the truth, as the right blob's
// centroid does; the right view sees the whole ball, the left `left_share` of its area (about 1:
// both views see the same part).
PairingFigures run_pairing(const CaptureOptions& options, double left_share, unsigned seed) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    WalkSettings s;
    s.start = {-0.3, 0, -6.5};
    const int frames = 20;
    const auto truth = synthetic_walk(frames, s);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> shift(0.5, 1.2), bias(-0.4, 0.4), sign(-1, 1), radius_ratio(1.12, 1.3);
    CaptureSession session(rig, walk_tracker_model(), options);
    PairingFigures out;
    double sum_sq = 0.0;
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> left, right;
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            if (!p.visible()) continue;
            const Eigen::Vector2d common_bias(bias(rng), bias(rng));
            const Eigen::Vector2d disc_shift((sign(rng) < 0 ? -1 : 1) * shift(rng), 0.0);
            const double r = 5.0, whole_area = 3.14159 * r * r;
            Blob a;
            a.colour_class = walk_markers()[m].colour;
            a.area = whole_area * left_share;
            a.confidence = 0.9;
            a.roundness = 0.9;
            a.centre = p.left + common_bias + disc_shift;
            a.centroid_offset = -disc_shift;
            a.radius = r * radius_ratio(rng);
            a.visible_fraction = 0.85;
            Blob b = a;
            b.centre = p.right + common_bias;
            b.centroid_offset = Eigen::Vector2d::Zero();
            b.radius = r;
            b.area = whole_area;
            b.visible_fraction = 1.0;
            left.push_back(a);
            right.push_back(b);
        }
        session.add_frame(left, right);
        for (const StereoLink& l : session.last_links()) {
            ++out.links;
            // The link table's point is the one handed to the tracker (a dropped link's too).
            double nearest = 1e9, best = 0.0;
            for (const Eigen::Vector3d& t : truth[static_cast<std::size_t>(f)]) {
                const Eigen::Vector3d e = l.point.rig - rig.world_to_rig(t);
                if (e.norm() < nearest) {
                    nearest = e.norm();
                    best = e.z();
                }
            }
            sum_sq += best * best;
            out.worst_depth_m = std::max(out.worst_depth_m, std::abs(best));
        }
    }
    out.kept = session.stats().points;
    out.depth_rms_m = out.links > 0 ? std::sqrt(sum_sq / out.links) : 0.0;
    return out;
}

}  // namespace

TEST(CaptureSessionPairing, ViewsSeeingTheSamePartAreTriangulatedFromTheirCentroids) {
    const StereoRig rig = StereoRig::paper();
    const double step = depth_resolution(rig, 6.5);
    for (unsigned seed : {1u, 2u, 3u}) {
        for (double share : {1.0, 0.95, 0.91}) {
            const PairingFigures on = run_pairing({}, share, seed);
            CaptureOptions off;
            off.same_part_min_area_ratio = 2.0;
            const PairingFigures without = run_pairing(off, share, seed);
            std::printf("seed %u, areas %.2f: kept %ld of %ld links (without: %ld), depth RMS %.0f mm (without: %.0f), "
                        "eq. 11 step %.0f mm\n",
                        seed, share, on.kept, on.links, without.kept, 1000 * on.depth_rms_m, 1000 * without.depth_rms_m,
                        1000 * step);
            ASSERT_GT(on.links, 200);
            EXPECT_EQ(on.kept, on.links) << "a link whose views see the same part was dropped";
            // The centroids' common bias cancels in the disparity: the depth is as good as the
            // truth's projection, well inside one eq. 11 step.
            EXPECT_LT(on.worst_depth_m, 0.2 * step);
            // Without it the wrong disc moves the depth by 0.5-1.2 px of disparity, and the radius
            // test drops most of those links.
            EXPECT_GT(without.depth_rms_m, 0.5 * step);
            EXPECT_LT(without.kept, on.links / 4);
        }
    }
}

TEST(CaptureSessionPairing, ViewsSeeingDifferentPartsStillFaceTheRadiusTest) {
    // The left view sees clearly less of each ball (part of it hidden there): its recovered
    // radius (1.12-1.3 of the true one) and the right's disagree, so the link is dropped.
    for (unsigned seed : {1u, 2u}) {
        const PairingFigures f = run_pairing({}, 0.75, seed);
        ASSERT_GT(f.links, 200);
        EXPECT_EQ(f.kept, 0) << "seed " << seed;
    }
}

namespace {

struct SplitFigures {
    long rejoined = 0, split_from_other_view = 0;
    long points_near = 0;       // triangulated points within 60 mm of the split marker's truth
    double worst_depth_m = 0.0; // of those, along the rig's axis
};

// The walk as blobs, every view's blob of the r_knee marker handed over as the two halves the
// detector's merged split would give (Blob::split): `offset_px` either side of the true centre
// along x in both views, each covering `area_share` of one marker's area. About 0.5 each is one
// ball smeared by motion blur; 0.7 each is two markers merged. Unless `right_split`, the right
// view keeps one blob covering `right_area_share` of one marker at the truth.
SplitFigures run_split(double offset_px, double area_share, unsigned seed, bool right_split = true,
                       double right_area_share = 1.4) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    WalkSettings s;
    s.start = {-0.3, 0, -6.5};
    const int frames = 12, r_knee = 14;
    const auto truth = synthetic_walk(frames, s);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.1, 0.1);
    CaptureSession session(rig, walk_tracker_model(), {});
    SplitFigures out;
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> left, right;
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            if (!p.visible()) continue;
            Blob b;
            b.colour_class = walk_markers()[m].colour;
            b.radius = rig.focal_px() * 0.0225 / p.depth_m;  // a 45 mm ball
            b.area = 3.14159 * b.radius * b.radius;
            b.confidence = 0.9;
            b.roundness = 1.0;
            for (int side = 0; side < 2; ++side) {
                const Eigen::Vector2d at = (side == 0 ? p.left : p.right) + Eigen::Vector2d(noise(rng), noise(rng));
                std::vector<Blob>& view = side == 0 ? left : right;
                if (static_cast<int>(m) != r_knee || (side == 1 && !right_split)) {
                    if (static_cast<int>(m) == r_knee) b.area = right_area_share * 3.14159 * b.radius * b.radius;
                    b.centre = at;
                    view.push_back(b);
                    continue;
                }
                for (const double sign : {-1.0, 1.0}) {
                    Blob half = b;
                    half.split = true;
                    half.centre = at + Eigen::Vector2d(sign * offset_px, 0.0);
                    half.area = area_share * b.area;
                    half.radius = std::sqrt(half.area / 3.14159) * 1.2;
                    view.push_back(half);
                }
            }
        }
        session.add_frame(left, right);
        const Eigen::Vector3d t = rig.world_to_rig(truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(r_knee)]);
        for (const StereoLink& l : session.last_links()) {
            if ((l.point.rig - t).norm() > 0.06) continue;
            ++out.points_near;
            out.worst_depth_m = std::max(out.worst_depth_m, std::abs((l.point.rig - t).z()));
        }
    }
    out.rejoined = session.stats().rejoined;
    out.split_from_other_view = session.stats().split_from_other_view;
    return out;
}

}  // namespace

TEST(CaptureSessionPairing, SplitHalvesOfOneMarkerArePutBackTogether) {
    const double step = depth_resolution(StereoRig::paper(), 6.5);
    for (unsigned seed : {1u, 2u})
        for (const double offset : {1.0, 1.5, 2.5}) {
            // One blurred ball: halves of half its area each, in both views.
            const SplitFigures one = run_split(offset, 0.5, seed);
            std::printf("one marker split %.1f px either side: %ld rejoined, %ld points near it, worst depth %.0f mm\n", offset,
                        one.rejoined, one.points_near, 1000 * one.worst_depth_m);
            EXPECT_EQ(one.rejoined, 24) << "12 frames, both views";
            EXPECT_EQ(one.points_near, 12) << "one point a frame";
            EXPECT_LT(one.worst_depth_m, 0.2 * step);
            // Two merged markers: halves of 0.7 of a marker each stay two blobs, two points a frame.
            const SplitFigures two = run_split(offset, 0.7, seed);
            EXPECT_EQ(two.rejoined, 0);
            EXPECT_EQ(two.points_near, 24) << "offset " << offset;
        }
}

TEST(CaptureSessionPairing, MergedPairSplitInOneViewIsCutInTheOther) {
    const double step = depth_resolution(StereoRig::paper(), 6.5);
    for (unsigned seed : {1u, 2u})
        for (const double offset : {1.0, 1.5, 2.5}) {  // 0.55-1.35 radii apart
            // Left: two halves of 0.7 of a marker each; right: one blob covering both.
            const SplitFigures f = run_split(offset, 0.7, seed, false, 1.4);
            std::printf("merged pair split %.1f px either side in the left view only: %ld cut in the right, %ld points near, "
                        "worst depth %.0f mm\n",
                        offset, f.split_from_other_view, f.points_near, 1000 * f.worst_depth_m);
            EXPECT_EQ(f.split_from_other_view, 12);
            EXPECT_EQ(f.points_near, 24) << "two points a frame";
            EXPECT_LT(f.worst_depth_m, 0.2 * step);
            // The right view sees only one of the two (the other hidden there): not cut.
            const SplitFigures one = run_split(offset, 0.7, seed, false, 1.0);
            EXPECT_EQ(one.split_from_other_view, 0);
        }
}
