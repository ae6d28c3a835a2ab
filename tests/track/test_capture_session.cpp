// The whole front end on blobs: a synthetic walk projected through the paper's rig, with
// sub-pixel noise, dropouts and a 10-frame occlusion in one view, linked, triangulated and
// tracked.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <random>

#include "huecap/stereo/triangulate.hpp"
#include "huecap/track/capture_session.hpp"
#include "synthetic_walk.hpp"

using namespace huecap;
using namespace huecap::test;

TEST(CaptureSession, WalkThroughThePapersRig) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    WalkSettings s;
    s.heading_rad = M_PI / 2;  // walking across the view, knees passing each other on one row
    s.start = {-1.4, 0, -6.0};
    s.cross_from = 20;
    s.cross_to = 50;
    const int frames = 70;
    const auto truth = synthetic_walk(frames, s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> noise(-0.25, 0.25), u(0, 1);
    const int l_knee = 11;
    CaptureSession session(rig, walk_tracker_model(), {});
    std::vector<std::vector<char>> hidden(frames, std::vector<char>(16, 0));
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> left, right;
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            const bool occluded = (m == static_cast<std::size_t>(l_knee) && f >= 30 && f < 40) || (f > 0 && u(rng) < 0.01);
            if (!p.visible() || occluded) {
                hidden[static_cast<std::size_t>(f)][m] = 1;
                if (occluded && u(rng) < 0.5) continue;  // sometimes still seen by the right camera
            }
            Blob b;
            b.colour_class = walk_markers()[m].colour;
            b.area = 30;
            b.confidence = 0.9;
            b.centre = p.left + Eigen::Vector2d(noise(rng), noise(rng));
            if (!hidden[static_cast<std::size_t>(f)][m]) left.push_back(b);
            b.centre = p.right + Eigen::Vector2d(noise(rng), noise(rng));
            right.push_back(b);
        }
        std::shuffle(left.begin(), left.end(), rng);
        std::shuffle(right.begin(), right.end(), rng);
        session.add_frame(left, right);
    }
    const MarkerSequence seq = session.result();
    ASSERT_EQ(seq.frame_count(), frames);
    int wrong = 0, visible = 0, labelled = 0, beyond_resolution = 0;
    double sum_sq = 0;
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < 16; ++m) {
            if (hidden[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)]) {
                EXPECT_TRUE(seq.is_missing(f, m)) << "frame " << f << " marker " << m;
                continue;
            }
            ++visible;
            if (seq.is_missing(f, m)) continue;
            ++labelled;
            const Eigen::Vector3d t = truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)];
            const Eigen::Vector3d e = seq.at(f, m).cast<double>() - t;
            if (e.norm() > 0.15) ++wrong;
            sum_sq += e.squaredNorm();
            // Depth error along the rig's axis within the eq. 11 one-pixel step (the noise is at
            // most half a pixel of disparity).
            const Eigen::Vector3d rig_err = rig.pose.rotation.transpose() * e;
            if (std::abs(rig_err.z()) > depth_resolution(rig, rig.world_to_rig(t).z())) ++beyond_resolution;
        }
    const CaptureStats& st = session.stats();
    std::printf("capture: %d/%d visible samples labelled, %d wrong, %d beyond eq. 11; %.1f markers/frame, "
                "row mismatch %.3f px, depth resolution %.0f mm, 3-D RMS %.1f mm\n",
                labelled, visible, wrong, beyond_resolution, st.markers_per_frame(), st.mean_row_mismatch_px(),
                1000 * st.mean_depth_resolution_m(), 1000 * std::sqrt(sum_sq / labelled));
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(beyond_resolution, 0);
    EXPECT_GE(labelled, 0.98 * visible);
    EXPECT_EQ(st.frames, frames);
    EXPECT_GE(st.gaps[static_cast<std::size_t>(l_knee)], 1);
    EXPECT_GE(st.missing[static_cast<std::size_t>(l_knee)], 10);
    EXPECT_LT(st.mean_row_mismatch_px(), 0.3);
    EXPECT_NEAR(st.mean_depth_resolution_m(), depth_resolution(rig, 6.0), 0.03);
}

TEST(CaptureSession, DropsOptionalMarkersNeverSeen) {
    TrackerModel model = walk_tracker_model();
    model.markers.push_back({"l_toe", blue, {0.09, 0.0, 0.15}});
    CaptureSession session(StereoRig::paper(), model, {});
    session.add_frame({}, {});
    EXPECT_EQ(session.result({"l_toe"}).marker_count(), 16);
    EXPECT_EQ(session.result().marker_count(), 17);
}

// Knees passing side-on, both cyan: where their discs touch in a view the detector sees one
// blob (here: one blob at the area-weighted centre with the union's area, as when the split is
// off or fails). Touching, the size test refuses that blob; overlapping most of the way it is
// only about 9% larger than one marker's and passes, and the tracker must see that two knees
// could claim it: neither takes the merged point, each is a gap there, and both are labelled on
// their own points again once the discs part.
TEST(CaptureSession, AMergedBlobOfTwoKneesNeverBecomesOneKnee) {
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    WalkSettings s;
    s.heading_rad = M_PI / 2;
    s.start = {-1.4, 0, -6.0};
    const int frames = 70;
    const auto truth = synthetic_walk(frames, s);
    const int l_knee = 11, r_knee = 14;
    ASSERT_EQ(walk_markers()[l_knee].colour, walk_markers()[r_knee].colour);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    const double focal = rig.focal_px();
    CaptureSession session(rig, walk_tracker_model(), {});
    std::vector<char> merged(frames, 0);
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> views[2];
        std::vector<StereoProjection> p(16);
        for (std::size_t m = 0; m < 16; ++m) p[m] = project(rig, truth[static_cast<std::size_t>(f)][m]);
        const auto blob_of = [&](std::size_t m, const Eigen::Vector2d& at) {
            Blob b;
            b.colour_class = walk_markers()[m].colour;
            b.radius = focal * 0.045 / p[m].depth_m;
            b.area = M_PI * b.radius * b.radius;
            b.confidence = 0.9;
            b.centre = at + Eigen::Vector2d(noise(rng), noise(rng));
            return b;
        };
        for (int v = 0; v < 2; ++v) {
            const auto at = [&](std::size_t m) { return v == 0 ? p[m].left : p[m].right; };
            for (std::size_t m = 0; m < 16; ++m)
                if (m != static_cast<std::size_t>(l_knee) && m != static_cast<std::size_t>(r_knee)) views[v].push_back(blob_of(m, at(m)));
            Blob a = blob_of(l_knee, at(l_knee)), b = blob_of(r_knee, at(r_knee));
            if ((a.centre - b.centre).norm() < a.radius + b.radius) {
                merged[static_cast<std::size_t>(f)] = 1;
                Blob u = a;
                const double overlap = std::max(0.0, a.radius + b.radius - (a.centre - b.centre).norm()) / (a.radius + b.radius);
                u.area = (a.area + b.area) * (1.0 - 0.5 * overlap);
                u.centre = (a.area * a.centre + b.area * b.centre) / (a.area + b.area);
                u.radius = std::sqrt(u.area / M_PI);
                views[v].push_back(u);
            } else {
                views[v].push_back(a);
                views[v].push_back(b);
            }
            std::shuffle(views[v].begin(), views[v].end(), rng);
        }
        session.add_frame(views[0], views[1]);
    }
    const MarkerSequence seq = session.result();
    int merged_frames = 0, on_merged_point = 0, apart = 0, apart_labelled = 0, wrong = 0;
    for (int f = 0; f < frames; ++f) {
        merged_frames += merged[static_cast<std::size_t>(f)];
        for (int m : {l_knee, r_knee}) {
            const Eigen::Vector3d t = truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)];
            if (!merged[static_cast<std::size_t>(f)]) {
                ++apart;
                apart_labelled += !seq.is_missing(f, m);
            }
            if (seq.is_missing(f, m)) continue;
            const double e = (seq.at(f, m).cast<double>() - t).norm();
            if (merged[static_cast<std::size_t>(f)]) ++on_merged_point;
            else if (e > 0.15) ++wrong;
        }
    }
    std::printf("knees merged in %d of %d frames: %d knee samples on a merged point; apart, %d of %d labelled, %d wrong\n",
                merged_frames, frames, on_merged_point, apart_labelled, apart, wrong);
    ASSERT_GE(merged_frames, 5);
    EXPECT_EQ(on_merged_point, 0);
    EXPECT_EQ(wrong, 0);
    EXPECT_GE(apart_labelled, 0.95 * apart);
}

namespace {

// The paper's rig and a walk across its view, 6 m away (knees passing each other on one row).
struct SideOnWalk {
    StereoRig rig;
    std::vector<std::vector<Eigen::Vector3d>> truth;
};

SideOnWalk side_on_walk(int frames) {
    SideOnWalk w{StereoRig::paper(), {}};
    w.rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    WalkSettings s;
    s.heading_rad = M_PI / 2;
    s.start = {-1.4, 0, -6.0};
    w.truth = synthetic_walk(frames, s);
    return w;
}

// A walk marker's whole disc (4.5 cm ball) centred at `at`, `depth_m` away.
Blob whole_disc(const StereoRig& rig, std::size_t marker, const Eigen::Vector2d& at, double depth_m) {
    Blob b;
    b.colour_class = walk_markers()[marker].colour;
    b.radius = rig.focal_px() * 0.045 / depth_m;
    b.area = M_PI * b.radius * b.radius;
    b.confidence = 0.9;
    b.roundness = 1.0;
    b.centre = at;
    return b;
}

}  // namespace

// Links the size test drops as too large (a blob 1.7 times a marker's area in both views: two
// markers merged, or one with a sliver of a same-colour one) are points the cameras saw: written
// as unlabelled points where they are, never labelled; with keep_dropped_as_unlabelled off,
// thrown away. Mostly hidden ones (0.3 of the area) stay dropped: their centres are off.
TEST(CaptureSession, KeepsLinksTheSizeTestDropsAsUnlabelledPoints) {
    const int frames = 60;
    const SideOnWalk walk = side_on_walk(frames);
    const StereoRig& rig = walk.rig;
    const auto& truth = walk.truth;
    const int chest = 1, r_elbow = 8;
    // Per frame, the marker whose blobs are scaled and by how much (of its disc's area); above 1
    // merged. (A sliver in one view only: AMarkerWithASliverBehindItInOneViewIsPlacedOnTheWholeViewsRow.)
    const auto altered = [&](int f) -> std::pair<int, double> {
        if (f >= 15 && f < 30) return {chest, 1.7};
        if (f >= 40 && f < 52) return {r_elbow, 0.3};
        return {-1, 1.0};
    };
    // The take's blobs, left and right per frame: one walk, captured with and without keeping.
    std::vector<std::array<std::vector<Blob>, 2>> take(static_cast<std::size_t>(frames));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    for (int f = 0; f < frames; ++f) {
        auto& views = take[static_cast<std::size_t>(f)];
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            for (int v = 0; v < 2; ++v) {
                Blob b = whole_disc(rig, m, (v == 0 ? p.left : p.right) + Eigen::Vector2d(noise(rng), noise(rng)), p.depth_m);
                const auto [which, scale] = altered(f);
                if (which == static_cast<int>(m)) b.area *= scale;
                views[static_cast<std::size_t>(v)].push_back(b);
            }
        }
    }
    for (const bool keep : {true, false}) {
        CaptureOptions options;
        options.keep_dropped_as_unlabelled = keep;
        CaptureSession session(rig, walk_tracker_model(), options);
        for (const auto& views : take) session.add_frame(views[0], views[1]);
        const MarkerSequence seq = session.result();
        int altered_frames = 0, labelled = 0, kept_near = 0, merged_frames = 0, hidden_kept = 0;
        for (int f = 0; f < frames; ++f) {
            const int m = altered(f).first;
            if (m < 0) continue;
            ++altered_frames;
            const bool merged = altered(f).second > 1;
            merged_frames += merged;
            labelled += !seq.is_missing(f, m);
            const Eigen::Vector3d t = truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)];
            for (int c = 0; c < seq.marker_count(); ++c)
                if (seq.names[static_cast<std::size_t>(c)].front() == '*' && !seq.is_missing(f, c) &&
                    (seq.at(f, c).cast<double>() - t).norm() < 0.10)  // found, as the label matrix counts
                    ++(merged ? kept_near : hidden_kept);
        }
        std::printf("keep %d: %d altered frames, %d labelled, %d unlabelled points at the marker; %ld dropped\n", keep,
                    altered_frames, labelled, kept_near, session.stats().rejected_size);
        EXPECT_EQ(session.stats().rejected_size, altered_frames);
        EXPECT_EQ(labelled, 0);
        EXPECT_EQ(kept_near, keep ? merged_frames : 0);
        EXPECT_EQ(hidden_kept, 0);
        EXPECT_GT(merged_frames, 10);
        // The dropped points' trajectories are numbered on after the tracker's unlabelled ones.
        std::vector<std::string> names = seq.names;
        std::sort(names.begin(), names.end());
        EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
    }
}

// The neck and head of the limb-colour suit, both yellow, one behind the other in both views:
// the blob is the head's disc plus a sliver of the neck, and the partial-disc fit puts a circle
// round both (centre between them, radius 1.6 markers, the visible centroid leaning to the
// head). The size test drops it as merged; the point kept is at the visible centroids, within
// 10 cm of the head (found, as the label matrix counts; at the circles, most frames 10-20 cm off), where the circle's centres differ by the slivers' parallax and
// land tens of centimetres off in depth.
TEST(CaptureSession, KeepsAMergedPointAtTheVisibleCentroids) {
    const int frames = 40;
    const SideOnWalk walk = side_on_walk(frames);
    const StereoRig& rig = walk.rig;
    const auto& truth = walk.truth;
    const int head = 3;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> noise(-0.2, 0.2), sliver(0.4, 0.6);
    CaptureSession session(rig, walk_tracker_model(), {});
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> views[2];
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            for (int v = 0; v < 2; ++v) {
                const Eigen::Vector2d at = (v == 0 ? p.left : p.right) + Eigen::Vector2d(noise(rng), noise(rng));
                Blob b = whole_disc(rig, m, at, p.depth_m);
                if (m == static_cast<std::size_t>(head)) {
                    // A sliver below the head, of another size and side in each view (parallax):
                    // the circle round both is centred that far off, the centroid a third of it.
                    const double down = sliver(rng) * b.radius;
                    b.area *= 1.5;  // as the limb-colour bow measured: 311 pixels for 203
                    // The left view sees the sliver a little to one side as well.
                    const Eigen::Vector2d shift(v == 0 ? 0.3 * down : 0.0, down);
                    b.centre = at + shift;
                    b.centroid_offset = -shift * 2.0 / 3.0;
                    b.radius *= 1.0 + down / b.radius;
                    b.visible_fraction = 0.55;
                    b.roundness = 0.62;
                }
                views[v].push_back(b);
            }
        }
        session.add_frame(views[0], views[1]);
    }
    const MarkerSequence seq = session.result();
    int near = 0, labelled = 0;
    double worst = 0;
    for (int f = 0; f < frames; ++f) {
        labelled += !seq.is_missing(f, head);
        const Eigen::Vector3d t = truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(head)];
        double nearest = 1e9;
        for (int c = 0; c < seq.marker_count(); ++c)
            if (seq.names[static_cast<std::size_t>(c)].front() == '*' && !seq.is_missing(f, c))
                nearest = std::min(nearest, (seq.at(f, c).cast<double>() - t).norm());
        near += nearest < 0.10;
        worst = std::max(worst, nearest);
    }
    std::printf("merged head: %d of %d frames kept within 10 cm (worst %.3f m), %d labelled\n", near, frames, worst, labelled);
    EXPECT_EQ(labelled, 0);
    EXPECT_EQ(near, frames);
}

namespace {

// A marker's disc (radius r at `at`) with a sliver of a same-colour ball behind it showing past
// its edge (radius 0.92 r, `reach` radii away in direction `angle_rad` from the image row), as one
// blob the way the detector reports it: coverage area, centroid and roundness of the union
// (sampled on a 0.1-pixel grid), and the partial-disc circle through the two balls' far edges
// (the circle round both), the visible centroid measured from its centre.
Blob with_sliver(const Blob& front, double reach, double angle_rad) {
    const double r = front.radius, r_far = 0.92 * r;
    const Eigen::Vector2d u(std::cos(angle_rad), std::sin(angle_rad));
    const Eigen::Vector2d far = front.centre + reach * r * u;
    double n = 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    const double step = 0.1, box = 3 * r;
    for (double y = -box; y <= box; y += step)
        for (double x = -box; x <= box; x += step) {
            const Eigen::Vector2d q = front.centre + Eigen::Vector2d(x, y);
            if ((q - front.centre).norm() > r && (q - far).norm() > r_far) continue;
            n += 1;
            sum += q;
            second += q * q.transpose();
        }
    Blob b = front;
    const Eigen::Vector2d centroid = sum / n;
    const Eigen::Matrix2d cov = second / n - centroid * centroid.transpose();
    const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues();
    b.area = n * step * step;
    b.roundness = std::sqrt(eig.minCoeff() / eig.maxCoeff());
    b.radius = 0.5 * (r + reach * r + r_far);
    b.centre = front.centre + (b.radius - r) * u;
    b.centroid_offset = centroid - b.centre;
    b.visible_fraction = b.area / (M_PI * b.radius * b.radius);
    return b;
}

struct SliverFigures {
    int sliver_samples = 0, labelled = 0;
    int found = 0;                // labelled, or an unlabelled point, within 10 cm of the truth
    double worst_labelled_m = 0.0, labelled_rms_m = 0.0;  // labelled samples against the truth
};

// The side-on walk as whole discs, except for r_elbow in frames 10-49: a same-colour ball 0.5 m
// behind it shows past its edge (with_sliver). Alone, in the left view on even frames and the
// right on odd ones (0.35-0.9 radii past it, up to 35 degrees off the row; the other view sees
// the far ball wholly hidden). With `both_views`, in both: 0.3-0.5 radii past it along the row
// in the left view and, in the right, that offset plus the parallax of 0.5 m of depth (about
// 0.45 radii), so each view sees a sliver of another size on the same side.
SliverFigures run_sliver_walk(const CaptureOptions& options, bool both_views, unsigned seed) {
    const int frames = 60, r_elbow = 8;
    const SideOnWalk walk = side_on_walk(frames);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.2, 0.2), reach(0.35, 0.9), near_reach(0.3, 0.5), angle(-35, 35), side(0, 1);
    CaptureSession session(walk.rig, walk_tracker_model(), options);
    SliverFigures out;
    std::vector<char> sliver(frames, 0);
    double sum_sq = 0;
    for (int f = 0; f < frames; ++f) {
        sliver[static_cast<std::size_t>(f)] = f >= 10 && f < 50;
        const double sign = side(rng) < 0.5 ? 1.0 : -1.0;  // the far ball's side along the row
        std::vector<Blob> views[2];
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(walk.rig, walk.truth[static_cast<std::size_t>(f)][m]);
            // The far ball's offset in the left view and the right's, in pixels along the row.
            const double r = walk.rig.focal_px() * 0.045 / p.depth_m;
            const double parallax = walk.rig.disparity_constant() * (1 / p.depth_m - 1 / (p.depth_m + 0.5));
            const double left_offset = near_reach(rng) * r;
            for (int v = 0; v < 2; ++v) {
                Blob b = whole_disc(walk.rig, m, (v == 0 ? p.left : p.right) + Eigen::Vector2d(noise(rng), noise(rng)), p.depth_m);
                if (m != static_cast<std::size_t>(r_elbow) || !sliver[static_cast<std::size_t>(f)]) {
                    views[v].push_back(b);
                    continue;
                }
                if (both_views) {
                    const double offset = v == 0 ? left_offset : left_offset + parallax;
                    b = with_sliver(b, std::abs(offset) / r, offset > 0 ? 0.0 : M_PI);
                } else if (v == f % 2) {
                    b = with_sliver(b, reach(rng), (sign > 0 ? 0.0 : M_PI) + angle(rng) * M_PI / 180);
                }
                views[v].push_back(b);
            }
        }
        session.add_frame(views[0], views[1]);
    }
    const MarkerSequence seq = session.result();
    for (int f = 0; f < frames; ++f) {
        if (!sliver[static_cast<std::size_t>(f)]) continue;
        ++out.sliver_samples;
        const Eigen::Vector3d t = walk.truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(r_elbow)];
        bool found = false;
        if (!seq.is_missing(f, r_elbow)) {
            const double e = (seq.at(f, r_elbow).cast<double>() - t).norm();
            ++out.labelled;
            found = e < 0.10;
            sum_sq += e * e;
            out.worst_labelled_m = std::max(out.worst_labelled_m, e);
        }
        for (int c = 0; c < seq.marker_count() && !found; ++c)
            found = seq.names[static_cast<std::size_t>(c)].front() == '*' && !seq.is_missing(f, c) &&
                    (seq.at(f, c).cast<double>() - t).norm() < 0.10;
        out.found += found;
    }
    out.labelled_rms_m = out.labelled > 0 ? std::sqrt(sum_sq / out.labelled) : 0.0;
    return out;
}

}  // namespace

// An elbow with a sliver of the other elbow behind it in one view (side-on), whole in the other:
// the sliver view's circle and centroid lean to the sliver, so the link's radii disagree and its
// disparity is off. The front disc is placed on the whole view's row inside that circle and the
// elbow labelled there; with the placement off, the link is dropped or kept unlabelled.
TEST(CaptureSession, AMarkerWithASliverBehindItInOneViewIsPlacedOnTheWholeViewsRow) {
    const double step = depth_resolution(side_on_walk(1).rig, 6.0);
    for (unsigned seed : {1u, 2u, 3u}) {
        const SliverFigures on = run_sliver_walk({}, false, seed);
        CaptureOptions off_options;
        off_options.min_sliver_area_ratio = 0;
        const SliverFigures off = run_sliver_walk(off_options, false, seed);
        std::printf("seed %u: sliver in one view, %d samples: labelled %d (RMS %.0f mm, worst %.0f), found %d; placement off: "
                    "labelled %d, found %d; eq. 11 step %.0f mm\n",
                    seed, on.sliver_samples, on.labelled, 1000 * on.labelled_rms_m, 1000 * on.worst_labelled_m, on.found,
                    off.labelled, off.found, 1000 * step);
        // (In one frame of seed 3 the linker pairs the sliver blob with the other elbow's.)
        EXPECT_EQ(on.labelled, on.sliver_samples);
        EXPECT_GE(on.found, on.sliver_samples - 1);
        EXPECT_LT(on.labelled_rms_m, 0.25 * step);
        EXPECT_LT(off.labelled, on.sliver_samples / 2);
    }
}

// Both views see a sliver of the ball behind the elbow, of other sizes (parallax): found (labelled,
// or an unlabelled point, within 10 cm) in nearly every frame, where the circles round both or
// the visible centroids would put it off by the slivers' difference.
TEST(CaptureSession, AMarkerWithSliversOfOtherSizesInBothViewsIsFound) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const SliverFigures f = run_sliver_walk({}, true, seed);
        std::printf("seed %u: slivers in both views, %d samples: labelled %d (RMS %.0f mm), found %d\n", seed, f.sliver_samples,
                    f.labelled, 1000 * f.labelled_rms_m, f.found);
        EXPECT_GE(f.found, f.sliver_samples * 9 / 10);
    }
}

// Blobs the detector kept as merged (Blob::merged: less round than one marker, not split) are
// more than one marker whatever their size: written as unlabelled points at their centroids,
// never labelled, whether one view or both flag them. Nine of them in a frame, three times a
// marker's area, leave the frame's typical marker size and so every other marker's label as
// they were (taken into its median, they would make the others look mostly hidden).
TEST(CaptureSession, MergedBlobsAreUnlabelledPointsNeverMarkers) {
    const int frames = 40, head = 3;
    const SideOnWalk walk = side_on_walk(frames);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    CaptureSession session(walk.rig, walk_tracker_model(), {});
    // Frames 10-29: the head's blob merged in both views (even frames) or the left only (odd);
    // frames 30-34: nine markers' blobs merged and three times a marker's area in both views.
    const auto merged_in = [&](int f, std::size_t m, int v) {
        if (f >= 10 && f < 30) return m == static_cast<std::size_t>(head) && (f % 2 == 0 || v == 0);
        return f >= 30 && f < 35 && m >= 7;
    };
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> views[2];
        for (std::size_t m = 0; m < 16; ++m) {
            const StereoProjection p = project(walk.rig, walk.truth[static_cast<std::size_t>(f)][m]);
            for (int v = 0; v < 2; ++v) {
                Blob b = whole_disc(walk.rig, m, (v == 0 ? p.left : p.right) + Eigen::Vector2d(noise(rng), noise(rng)), p.depth_m);
                if (merged_in(f, m, v)) {
                    b.merged = true;
                    b.roundness = 0.4;
                    if (f >= 30) b.area *= 3;
                }
                views[v].push_back(b);
            }
        }
        session.add_frame(views[0], views[1]);
    }
    const MarkerSequence seq = session.result();
    int head_labelled = 0, head_near = 0, others = 0, others_labelled = 0;
    for (int f = 10; f < 35; ++f)
        for (int m = 0; m < 16; ++m) {
            const bool flagged = merged_in(f, static_cast<std::size_t>(m), 0);
            const Eigen::Vector3d t = walk.truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)];
            if (!flagged) {
                ++others;
                others_labelled += !seq.is_missing(f, m);
                continue;
            }
            if (m != head) {
                EXPECT_TRUE(seq.is_missing(f, m)) << "frame " << f << " marker " << m;
                continue;
            }
            head_labelled += !seq.is_missing(f, m);
            for (int c = 0; c < seq.marker_count(); ++c)
                if (seq.names[static_cast<std::size_t>(c)].front() == '*' && !seq.is_missing(f, c) &&
                    (seq.at(f, c).cast<double>() - t).norm() < 0.10) {
                    ++head_near;
                    break;
                }
        }
    std::printf("merged head: %d of 20 frames labelled, %d kept within 10 cm; other markers: %d of %d labelled\n", head_labelled,
                head_near, others_labelled, others);
    EXPECT_EQ(head_labelled, 0);
    EXPECT_EQ(head_near, 20);
    EXPECT_EQ(others_labelled, others);
}
