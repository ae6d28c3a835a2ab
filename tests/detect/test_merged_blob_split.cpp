// Two same-colour markers merged into one blob are split by shape into two discs; a single
// marker, whole or partly hidden, never is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "detector_fixture.hpp"
#include "huecap/detect/merged_blob_split.hpp"

using namespace huecap;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The outline of the union of two discs as rays from `from` see it (the union is star-shaped
// about any point inside both discs): on each ray, the farthest edge crossing.
std::vector<OutlinePoint> union_outline(const Eigen::Vector2d& c1, double r1, const Eigen::Vector2d& c2, double r2,
                                        const Eigen::Vector2d& from, int rays = 96) {
    std::vector<OutlinePoint> out;
    for (int k = 0; k < rays; ++k) {
        const Eigen::Vector2d u(std::cos(2 * kPi * k / rays), std::sin(2 * kPi * k / rays));
        double best = 0;
        Eigen::Vector2d normal = u;
        for (const auto& [c, r] : {std::pair{c1, r1}, std::pair{c2, r2}}) {
            const Eigen::Vector2d o = from - c;
            const double b = o.dot(u), disc = b * b - (o.squaredNorm() - r * r);
            if (disc < 0) continue;
            const double s = -b + std::sqrt(disc);
            if (s > best) {
                best = s;
                normal = (from + s * u - c).normalized();
            }
        }
        out.push_back({from + best * u, normal});
    }
    return out;
}

// A sphere of `radius_px` in the synthetic camera drawn with its image centre at `at`.
SyntheticSphere sphere_at(const SyntheticImageSpec& spec, const Eigen::Vector2d& at, double radius_px, double depth_mm,
                          int colour_class) {
    SyntheticSphere s;
    s.radius_mm = radius_px * depth_mm / spec.focal_px;
    s.centre_mm = {(at.x() - spec.principal_px.x()) * depth_mm / spec.focal_px,
                   (at.y() - spec.principal_px.y()) * depth_mm / spec.focal_px, depth_mm};
    s.srgb = test::shipped_colours().classes[static_cast<std::size_t>(colour_class)].display_srgb;
    s.colour_class = colour_class;
    return s;
}

}  // namespace

TEST(MergedBlobSplit, OverlapAreaOfTwoDiscs) {
    EXPECT_DOUBLE_EQ(disc_overlap_area({0, 0}, 2, {5, 0}, 2), 0.0);
    EXPECT_NEAR(disc_overlap_area({0, 0}, 2, {0.5, 0}, 1), kPi, 1e-12);  // the small one inside
    // Two unit discs one radius apart: 2 pi / 3 - sqrt(3) / 2.
    EXPECT_NEAR(disc_overlap_area({0, 0}, 1, {1, 0}, 1), 2 * kPi / 3 - std::sqrt(3.0) / 2, 1e-12);
}

TEST(MergedBlobSplit, RecoversBothCirclesOfAnExactUnion) {
    int cases = 0;
    for (const double radius : {4.0, 7.0, 12.0})
        for (const double ratio : {1.0, 0.8})
            for (const double separation : {0.5, 0.8, 1.2, 1.6, 1.9})
                for (const double angle : {0.0, 0.7, 2.0}) {
                    const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
                    const double r2 = ratio * radius;  // separation in mean radii
                    const Eigen::Vector2d c1(30, 20), c2 = c1 + separation * 0.5 * (radius + r2) * u;
                    const Eigen::Vector2d mid = 0.5 * (c1 + c2);
                    const std::vector<OutlinePoint> outline = union_outline(c1, radius, c2, r2, mid);
                    const double area = kPi * (radius * radius + r2 * r2) - disc_overlap_area(c1, radius, c2, r2);
                    const MergedSplit s = split_merged_outline(outline, mid, u, area);
                    const std::string what = "r " + std::to_string(radius) + " ratio " + std::to_string(ratio) +
                                             " separation " + std::to_string(separation);
                    ASSERT_TRUE(s.ok) << what << ": rms " << s.rms_px << ", one circle " << s.single_rms_px << ", arcs "
                                      << s.arc_deg[0] << " " << s.arc_deg[1];
                    const int first = (s.centre[0] - c1).norm() < (s.centre[1] - c1).norm() ? 0 : 1;
                    EXPECT_LT((s.centre[first] - c1).norm(), 0.01) << what;
                    EXPECT_LT((s.centre[1 - first] - c2).norm(), 0.01) << what;
                    EXPECT_NEAR(s.radius[first], radius, 0.01) << what;
                    EXPECT_NEAR(s.radius[1 - first], r2, 0.01) << what;
                    EXPECT_NEAR(s.area[0] + s.area[1], area, 1e-6 * area) << what;
                    ++cases;
                }
    EXPECT_EQ(cases, 90);
}

TEST(MergedBlobSplit, LeavesOneCircleAndACutCircleWhole) {
    for (const double radius : {4.0, 9.0}) {
        const Eigen::Vector2d c(15, 15);
        // A whole disc: two coincident discs fit as well as one, which is not a split.
        const std::vector<OutlinePoint> whole = union_outline(c, radius, c, radius, c);
        EXPECT_FALSE(split_merged_outline(whole, c, {1, 0}, kPi * radius * radius).ok) << radius;
        // A disc cut by a straight edge (a limb in front), 10% to 50% hidden.
        for (const double cut : {0.6, 0.3, 0.0}) {
            std::vector<OutlinePoint> outline;
            const Eigen::Vector2d from = c - Eigen::Vector2d(0.4 * radius, 0);
            for (int k = 0; k < 96; ++k) {
                const Eigen::Vector2d u(std::cos(2 * kPi * k / 96), std::sin(2 * kPi * k / 96));
                const Eigen::Vector2d o = from - c;
                const double b = o.dot(u);
                double s = -b + std::sqrt(b * b - (o.squaredNorm() - radius * radius));
                Eigen::Vector2d normal = (from + s * u - c).normalized();
                if (u.x() > 1e-9 && from.x() + s * u.x() > c.x() + cut * radius) {
                    s = (c.x() + cut * radius - from.x()) / u.x();
                    normal = {1, 0};
                }
                outline.push_back({from + s * u, normal});
            }
            const double d = cut;
            const double area = radius * radius * (kPi - (std::acos(d) - d * std::sqrt(1 - d * d)));
            const MergedSplit s = split_merged_outline(outline, from, {0, 1}, area);
            EXPECT_FALSE(s.ok) << "radius " << radius << " cut " << cut << ": rms " << s.rms_px << " vs " << s.single_rms_px
                               << ", arcs " << s.arc_deg[0] << " " << s.arc_deg[1] << ", radii " << s.radius[0] << " "
                               << s.radius[1];
        }
    }
}

// Through the detector on rendered spheres: pairs of one colour at overlaps from barely touching
// to 60% of a radius apart, 4 to 12 px, noise 0 to 4 levels, the near one hiding part of the far.
TEST(MergedBlobSplit, DetectorSplitsTwoOverlappingMarkersOfOneColour) {
    DetectorOptions options;
    options.merged_split_max_roundness = 0.95;
    MarkerDetector detector(test::shared_lut(), options);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Blob> blobs;
    int pairs = 0, split = 0, merged_as_one = 0;
    double worst = 0, sum = 0;
    long measured = 0;
    for (const double noise : {0.0, 2.0, 4.0})
        for (int image = 0; image < 4; ++image) {
            SyntheticImageSpec spec;
            spec.noise_sigma = noise;
            spec.seed = static_cast<std::uint32_t>(100 * noise + image);
            std::vector<std::array<Eigen::Vector2d, 2>> truth_centres;
            for (int k = 0; k < 12; ++k) {
                const double r = 4.0 + 8.0 * unit(rng);
                const double separation = 0.6 + 1.3 * unit(rng);  // radii
                const double angle = kPi * unit(rng);
                const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
                const Eigen::Vector2d at(60 + 100 * (k % 6) + 10 * unit(rng), 110 + 230 * (k / 6) + 10 * unit(rng));
                const Eigen::Vector2d a = at - 0.5 * separation * r * u, b = at + 0.5 * separation * r * u;
                const int cls = k % static_cast<int>(test::shipped_colours().classes.size());
                const double depth = 5000 + 400 * unit(rng);
                spec.spheres.push_back(sphere_at(spec, a, r, depth, cls));
                spec.spheres.push_back(sphere_at(spec, b, r * (0.9 + 0.1 * unit(rng)), depth + 60, cls));
                truth_centres.push_back({a, b});
            }
            const cv::Mat picture = render_synthetic_markers(spec);
            detector.detect(picture, blobs);
            for (const auto& pair : truth_centres) {
                ++pairs;
                std::array<double, 2> nearest{1e9, 1e9};
                int near_both = 0;
                for (const Blob& blob : blobs) {
                    for (std::size_t i = 0; i < 2; ++i) nearest[i] = std::min(nearest[i], (blob.centre - pair[i]).norm());
                    const Eigen::Vector2d mid = 0.5 * (pair[0] + pair[1]);
                    // (A blob flagged merged is kept as such, never as one marker.)
                    near_both += !blob.merged && (blob.centre - mid).norm() < 0.25 * (pair[0] - pair[1]).norm();
                }
                if (nearest[0] < 1.0 && nearest[1] < 1.0) {
                    ++split;
                    for (double e : nearest) {
                        sum += e;
                        worst = std::max(worst, e);
                        ++measured;
                    }
                }
                merged_as_one += near_both;
            }
        }
    std::printf("  merged pairs: %d of %d split, centre error mean %.3f max %.3f px; %d blobs left at a pair's middle\n",
                split, pairs, sum / std::max(1L, measured), worst, merged_as_one);
    EXPECT_GE(split, pairs * 9 / 10);
    EXPECT_LT(sum / std::max(1L, measured), 0.25);
    EXPECT_LT(worst, 0.8);
    EXPECT_EQ(merged_as_one, 0);  // a merged blob never stands for one marker
}

// Through the detector: a marker with a bite out of it where a nearer marker of another colour
// hides it (pelvis in front of a hip on `huecap demo`'s walk, which the split used to cut into
// two discs 0.4 radii apart), bites of 5% to 45% of its radius, 4 to 9 px, noise 0 to 4 levels:
// it stays one blob, near its true centre.
TEST(MergedBlobSplit, DetectorLeavesAMarkerPartlyHiddenByAnotherWhole) {
    DetectorOptions options;
    options.merged_split_max_roundness = 0.95;
    MarkerDetector detector(test::shared_lut(), options);
    const int classes = static_cast<int>(test::shipped_colours().classes.size());
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Blob> blobs;
    int markers = 0, split = 0, found = 0;
    for (const double noise : {0.0, 2.0, 4.0})
        for (int image = 0; image < 4; ++image) {
            SyntheticImageSpec spec;
            spec.noise_sigma = noise;
            spec.seed = static_cast<std::uint32_t>(7 + 100 * noise + image);
            std::vector<std::pair<Eigen::Vector2d, int>> hidden;  // centre and class of each bitten marker
            for (int k = 0; k < 12; ++k) {
                const double r = 4.0 + 5.0 * unit(rng);
                const double bite = 0.05 + 0.4 * unit(rng);  // of r: how deep the nearer marker cuts
                const double angle = 2 * kPi * unit(rng);
                const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
                const Eigen::Vector2d at(60 + 100 * (k % 6) + 10 * unit(rng), 110 + 230 * (k / 6) + 10 * unit(rng));
                const int cls = k % classes, front_cls = (k + 1 + k / 6) % classes;
                const double depth = 5000 + 400 * unit(rng);
                spec.spheres.push_back(sphere_at(spec, at, r, depth, cls));
                spec.spheres.push_back(sphere_at(spec, at + (2.0 - bite) * r * u, r, depth - 80, front_cls));
                hidden.emplace_back(at, cls);
            }
            const cv::Mat picture = render_synthetic_markers(spec);
            detector.detect(picture, blobs);
            for (const auto& [at, cls] : hidden) {
                ++markers;
                int near = 0;
                bool any_split = false;
                for (const Blob& blob : blobs)
                    if (blob.colour_class == cls && (blob.centre - at).norm() < 6.0) {
                        ++near;
                        any_split = any_split || blob.split;
                    }
                split += any_split;
                found += near == 1;
            }
        }
    std::printf("  markers bitten by a nearer one: %d of %d split, %d found as one blob\n", split, markers, found);
    EXPECT_EQ(split, 0);
    EXPECT_GE(found, markers * 95 / 100);
}
