// Partly hidden markers: the circle through the visible outline gives the whole disc, where the
// coverage centroid is pulled towards the visible part.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "detector_fixture.hpp"
#include "huecap/detect/disc_fit.hpp"

using namespace huecap;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Points on a circle every `step_deg`, keeping those on the far side of the chord x' = cut (in
// the circle's frame rotated by `angle`), plus points along that chord: a disc cut by an edge.
std::vector<OutlinePoint> cut_circle_outline(const Eigen::Vector2d& c, double r, double cut, double angle,
                                             double step_deg = 4.0) {
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
    std::vector<OutlinePoint> points;
    for (double a = 0; a < 360; a += step_deg) {
        const double ca = std::cos(a * kPi / 180), sa = std::sin(a * kPi / 180);
        if (r * ca <= cut) points.push_back({c + r * (ca * u + sa * v), ca * u + sa * v});
    }
    if (cut < r) {
        const double half = std::sqrt(r * r - cut * cut);
        for (double s = -half; s <= half; s += 0.7) points.push_back({c + cut * u + s * v, u});
    }
    return points;
}

}  // namespace

TEST(DiscFit, RecoversTheCircleOfADiscCutByAChord) {
    const Eigen::Vector2d c(41.3, 17.8);
    for (const double cut : {8.0, 4.0, 1.0, 0.0}) {
        const DiscFit fit = fit_visible_disc(cut_circle_outline(c, 8.0, cut, 0.7));
        ASSERT_TRUE(fit.ok) << "cut at " << cut;
        EXPECT_LT((fit.centre - c).norm(), 1e-6) << "cut at " << cut;
        EXPECT_NEAR(fit.radius, 8.0, 1e-6);
        EXPECT_GE(fit.arc_deg, 175.0);
    }
}

TEST(DiscFit, RefusesAnArcTooShortToFixTheCentre) {
    // A third of the circle (plus its chord) leaves the centre undetermined along the chord's normal.
    const DiscFit fit = fit_visible_disc(cut_circle_outline({0, 0}, 8.0, -4.0, 0.0));
    EXPECT_FALSE(fit.ok);
    EXPECT_FALSE(fit_visible_disc({{{0, 0}, {-1, 0}}, {{1, 0}, {1, 0}}, {{0, 1}, {0, 1}}}).ok);  // too few points
}

TEST(DiscFit, RayOutlineOfExactCoverageLiesOnTheCircle) {
    const Eigen::Vector2d c(10.37, 9.71);
    const double r = 7.3;
    const int w = 22, h = 22;
    std::vector<float> coverage(static_cast<std::size_t>(w * h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            coverage[static_cast<std::size_t>(y * w + x)] =
                static_cast<float>(disc_box_area(c, r, x - 0.5, y - 0.5, x + 0.5, y + 0.5));
    std::vector<OutlinePoint> outline;
    ray_outline(coverage, w, h, {100, 200}, Eigen::Vector2d(109.2, 208.9), 48, outline);
    ASSERT_EQ(outline.size(), 48u);
    double worst = 0;
    for (const auto& p : outline) worst = std::max(worst, std::abs((p.at - Eigen::Vector2d(100, 200) - c).norm() - r));
    EXPECT_LT(worst, 0.2);
    const DiscFit fit = fit_visible_disc(outline);
    ASSERT_TRUE(fit.ok);
    EXPECT_LT((fit.centre - Eigen::Vector2d(100, 200) - c).norm(), 0.02);
    EXPECT_NEAR(fit.radius, r, 0.05);
}

// 360 degrees less the longest cyclic run of empty 5-degree bins, against a count of every run
// from every start, on generated patterns: none, all, one bin, runs across the wrap-around.
TEST(DiscFit, CoveredArcIsTheCircleLessTheLongestGap) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 2000; ++trial) {
        std::array<bool, 72> bins{};
        const double fill = trial % 4 == 0 ? 0.02 : std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        for (auto& b : bins) b = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < fill;
        if (trial == 0) bins.fill(false);
        if (trial == 1) bins.fill(true);
        int longest = 0;
        for (int start = 0; start < 72; ++start) {
            int run = 0;
            while (run < 72 && !bins[static_cast<std::size_t>((start + run) % 72)]) ++run;
            longest = std::max(longest, run);
        }
        ASSERT_EQ(covered_arc_deg(bins), 5.0 * (72 - longest)) << "trial " << trial;
    }
}

// The detector traces a blob once with kMergedOutlineRays and gives the partial-disc fit every
// other ray: that must be the outline traced with kDiscOutlineRays, to the last bit, on discs of
// many sizes and positions, whole, cut by a limb, blurred, noisy and at the window's edge; and a
// ray traced in a pair must end where it ends traced alone.
TEST(DiscFit, EveryOtherRayIsTheOutlineOfHalfTheRays) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 300; ++trial) {
        const int w = 8 + static_cast<int>(40 * unit(rng)), h = 8 + static_cast<int>(40 * unit(rng));
        const Eigen::Vector2d c(w * (0.2 + 0.6 * unit(rng)), h * (0.2 + 0.6 * unit(rng)));
        const double r = 1.5 + 0.4 * std::min(w, h) * unit(rng), cut = r * (2 * unit(rng) - 0.5), angle = 2 * kPi * unit(rng);
        const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
        const double noise = trial % 3 == 0 ? 0.0 : 0.1 * unit(rng);
        std::vector<float> coverage(static_cast<std::size_t>(w * h));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                double a = disc_box_area(c, r, x - 0.5, y - 0.5, x + 0.5, y + 0.5);
                if ((Eigen::Vector2d(x, y) - c).dot(u) > cut) a *= 0.1;  // behind the limb
                a = std::clamp(a + noise * (unit(rng) - 0.5), 0.0, 1.0);
                coverage[static_cast<std::size_t>(y * w + x)] = static_cast<float>(a);
            }
        const Eigen::Vector2d origin(100 * unit(rng), 100 * unit(rng));
        const Eigen::Vector2d centre = origin + c + Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5);
        std::vector<OutlinePoint> merged, disc, half, alone;
        ray_outline(coverage, w, h, origin, centre, kMergedOutlineRays, merged);
        ray_outline(coverage, w, h, origin, centre, kDiscOutlineRays, disc);
        every_other_ray(merged, half);
        // Rays are traced two at a time where the processor can; one ray alone is traced by
        // itself. The first ray of any count points along +x.
        ray_outline(coverage, w, h, origin, centre, 1, alone);
        ASSERT_EQ(alone[0].at.x(), disc[0].at.x()) << "trial " << trial;
        ASSERT_EQ(alone[0].at.y(), disc[0].at.y()) << "trial " << trial;
        ASSERT_EQ(half.size(), disc.size());
        for (std::size_t k = 0; k < disc.size(); ++k) {
            // Bitwise: EXPECT_EQ on doubles compares exactly.
            ASSERT_EQ(half[k].at.x(), disc[k].at.x()) << "trial " << trial << " ray " << k;
            ASSERT_EQ(half[k].at.y(), disc[k].at.y()) << "trial " << trial << " ray " << k;
            ASSERT_EQ(half[k].outward.x(), disc[k].outward.x()) << "trial " << trial << " ray " << k;
            ASSERT_EQ(half[k].outward.y(), disc[k].outward.y()) << "trial " << trial << " ray " << k;
        }
    }
}

// Spheres partly behind a grey limb (an ellipse drawn over them), through the real detector: the
// centre stays on the whole disc's centre while the centroid of what shows moves by pixels.
TEST(DiscFit, DetectorPlacesPartlyHiddenMarkersAtTheirWholeDisc) {
    MarkerDetector detector(test::shared_lut());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto& classes = test::shipped_colours().classes;
    std::vector<Blob> blobs;
    std::vector<SyntheticMarkerTruth> truth;
    int measured = 0, heavy = 0;
    double worst = 0, sum = 0, worst_centroid_heavy = 1e9, worst_fraction = 0, radius_bias = 0, worst_radius = 0;
    for (int image = 0; image < 12; ++image) {
        SyntheticImageSpec spec;
        spec.noise_sigma = 2.0;
        std::vector<double> cut;  // per sphere: the limb's edge, in radii from its centre
        std::vector<Eigen::Vector2d> drawn_at;  // per sphere: its image centre
        for (int k = 0; k < 12; ++k) {
            const double depth = 4000 + 3000 * unit(rng);
            const Eigen::Vector2d at(60 + 105 * (k % 6) + 10 * unit(rng), 110 + 230 * (k / 6) + 10 * unit(rng));
            SyntheticSphere s;
            s.radius_mm = 45;
            s.centre_mm = {(at.x() - spec.principal_px.x()) * depth / spec.focal_px,
                           (at.y() - spec.principal_px.y()) * depth / spec.focal_px, depth};
            const int cls = static_cast<int>(k % classes.size());
            s.srgb = classes[static_cast<std::size_t>(cls)].display_srgb;
            s.colour_class = cls;
            spec.spheres.push_back(s);
            // A limb 60 px wide whose edge cuts the disc at 0.9 .. -0.1 radii from its centre.
            const double r = spec.focal_px * s.radius_mm / depth;
            const double edge = r * (0.9 - 1.0 * unit(rng)), angle = 2 * kPi * unit(rng);
            const Eigen::Vector2d normal(std::cos(angle), std::sin(angle));
            SyntheticBody limb;
            limb.centre_px = at + (edge + 30.0) * normal;
            limb.semi_axes_px = {30.0, 80.0};
            limb.angle_rad = angle;
            limb.srgb = {140, 140, 140};
            spec.occluders.push_back(limb);
            cut.push_back(edge / r);
            drawn_at.push_back(at);
        }
        const cv::Mat picture = render_synthetic_markers(spec, &truth);
        detector.detect(picture, blobs);
        std::vector<int> hit;
        test::match_blobs(blobs, truth, 1.0, &hit);
        for (std::size_t t = 0; t < truth.size(); ++t) {
            if (hit[t] < 0) continue;  // mostly hidden: too little left to be a marker
            const Blob& b = blobs[static_cast<std::size_t>(hit[t])];
            const double r = truth[t].radius_px;
            // The visible share of a disc cut d radii from its centre: 1 - (acos d - d sqrt(1 - d^2)) / pi.
            // Truth comes far to near; find the sphere by where it was drawn.
            std::size_t k = 0;
            for (std::size_t j = 1; j < drawn_at.size(); ++j)
                if ((drawn_at[j] - truth[t].centre_px).norm() < (drawn_at[k] - truth[t].centre_px).norm()) k = j;
            const double d = cut[k];
            const double visible = 1.0 - (std::acos(d) - d * std::sqrt(1 - d * d)) / kPi;
            if (visible < 0.55 || visible > 0.9) continue;  // above 90% the centroid's shift is small
            const double e = (b.centre - truth[t].centre_px).norm();
            ++measured;
            sum += e;
            worst = std::max(worst, e);
            worst_fraction = std::max(worst_fraction, std::abs(b.visible_fraction - visible));
            radius_bias += b.radius - r;
            worst_radius = std::max(worst_radius, std::abs(b.radius - r));
            if (visible < 0.8) {
                ++heavy;
                // What the centroid of the visible part would have given.
                const double shift = 2.0 / 3.0 * std::pow(1 - d * d, 1.5) * r / (kPi * visible);
                worst_centroid_heavy = std::min(worst_centroid_heavy, shift);
            }
        }
    }
    std::printf("  partly hidden markers (55-90%% visible): %d measured, centre error mean %.3f max %.3f px; "
                "%d under 80%% visible, whose visible-part centroid is >= %.2f px off; visible fraction within %.3f; radius error mean %.3f max %.3f px\n",
                measured, sum / measured, worst, heavy, worst_centroid_heavy, worst_fraction, radius_bias / measured, worst_radius);
    EXPECT_GT(measured, 60);
    EXPECT_GT(heavy, 20);
    EXPECT_LT(sum / measured, 0.25);
    EXPECT_LT(worst, 0.6);
    EXPECT_GT(worst_centroid_heavy, 1.5 * worst);  // the visible part's centroid could not pass
    EXPECT_LT(worst_fraction, 0.15);
    EXPECT_LT(worst_radius, 0.5);
}

// The bins the fits count arcs in: the polynomial's answer is atan2's formula's, to the last bit,
// on random directions of every size, on both sides of every bin edge at distances down to
// 1e-12 rad (where the polynomial must hand over to atan2), on the axes and at signed zeros.
TEST(DiscFit, AngleBinIsTheAtan2Formulas) {
    const auto reference = [](double x, double y) {
        return static_cast<std::size_t>(std::min(71.0, (std::atan2(y, x) + kPi) / (2 * kPi) * 72));
    };
    long checked = 0, differ = 0;
    const auto check = [&](double x, double y) {
        ++checked;
        differ += angle_bin_72(x, y) != reference(x, y);
    };
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-30.0, 30.0);
    for (int i = 0; i < 300000; ++i) {
        const double scale = std::exp2(exponent(rng));
        check(scale * unit(rng), scale * unit(rng));
    }
    for (int k = 0; k <= 72; ++k)
        for (const double offset : {0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, -1e-6, 3e-6, -3e-6, 1e-4, -1e-4})
            for (const double radius : {1e-3, 0.7, 13.0, 4e5}) {
                const double angle = -kPi + k * (2 * kPi / 72) + offset;
                check(radius * std::cos(angle), radius * std::sin(angle));
            }
    for (const double x : {-2.5, -0.0, 0.0, 2.5})
        for (const double y : {-2.5, -0.0, 0.0, 2.5}) check(x, y);
    EXPECT_EQ(differ, 0) << "of " << checked;
    EXPECT_EQ(angle_bin_72(-1.0, 0.0), 71u);   // +180 degrees: the last bin
    EXPECT_EQ(angle_bin_72(-1.0, -0.0), 0u);   // -180 degrees: the first
    EXPECT_EQ(angle_bin_72(1.0, 1e-300), 36u);
}
