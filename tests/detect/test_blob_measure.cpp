// The detector's measuring steps (blob_measure.hpp), each alone: on generated masks, coverage
// maps and synthetic markers whose exact answers are known; then all of them in order, which
// must give what MarkerDetector::detect gives.
#include <gtest/gtest.h>

#include <random>

#include "detector_fixture.hpp"
#include "huecap/detect/blob_measure.hpp"

namespace {

using namespace huecap;
using huecap::test::shared_lut;
using huecap::test::shipped_colours;

// One marker of class 0 (or `srgb`) on a grey background: its runs, as one component.
struct OneMarker {
    cv::Mat image;
    std::vector<ClassRun> runs;
    std::vector<int> row_first_run, run_order;
    ClassComponent component;
    SyntheticMarkerTruth truth;
};

OneMarker one_marker(double cx, double cy, double radius_px, std::uint32_t seed = 1, double noise = 0.0,
                     std::vector<SyntheticBody> occluders = {}) {
    SyntheticImageSpec spec;
    spec.width = 120;
    spec.height = 100;
    spec.noise_sigma = noise;
    spec.seed = seed;
    spec.occluders = std::move(occluders);
    SyntheticSphere s;
    const double z = 3000.0;
    s.centre_mm = {(cx - spec.principal_px.x()) * z / spec.focal_px, (cy - spec.principal_px.y()) * z / spec.focal_px, z};
    s.radius_mm = radius_px * z / spec.focal_px;
    s.colour_class = 0;
    s.srgb = shipped_colours().classes[0].display_srgb;
    spec.spheres.push_back(s);
    OneMarker m;
    std::vector<SyntheticMarkerTruth> truth;
    m.image = render_synthetic_markers(spec, &truth);
    m.truth = truth.at(0);
    extract_class_runs(m.image, *shared_lut(), 0, m.image.rows, m.runs, m.row_first_run);
    EXPECT_FALSE(m.runs.empty());
    ClassComponent& c = m.component;
    c.x0 = m.image.cols;
    c.y0 = m.image.rows;
    c.x1 = c.y1 = -1;
    for (std::size_t i = 0; i < m.runs.size(); ++i) {
        const ClassRun& r = m.runs[i];
        EXPECT_EQ(r.colour_class, 0);
        m.run_order.push_back(static_cast<int>(i));
        c.count += r.x1 - r.x0;
        c.x0 = std::min(c.x0, r.x0);
        c.x1 = std::max(c.x1, r.x1 - 1);
        c.y0 = std::min(c.y0, r.y);
        c.y1 = std::max(c.y1, r.y);
    }
    c.run_count = static_cast<int>(m.runs.size());
    return m;
}

TEST(BlobMeasure, WindowIsTheBoxGrownByFringeAndRingClippedToTheImage) {
    ClassComponent c;
    c.x0 = 10;
    c.x1 = 19;
    c.y0 = 1;
    c.y1 = 5;
    const BlobWindow w = blob_window(c, 2, 22, 100);
    EXPECT_EQ(w.x0, 6);
    EXPECT_EQ(w.y0, 0);    // clipped at the top
    EXPECT_EQ(w.w, 16);    // 6..21, clipped at the right
    EXPECT_EQ(w.h, 10);    // 0..9
}

TEST(BlobMeasure, ChessboardDistanceMatchesBruteForceOnRandomMasks) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 40; ++trial) {
        const int w = 3 + static_cast<int>(rng() % 40), h = 3 + static_cast<int>(rng() % 30);
        const double density = (trial % 4 == 0) ? 0.0 : 0.002 + 0.1 * (rng() % 100) / 100.0;
        std::bernoulli_distribution on(density);
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(w * h));
        for (auto& m : mask) m = on(rng) ? 1 : 0;
        std::vector<std::uint8_t> distance;
        chessboard_distance(mask, w, h, distance);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                int best = 255;
                for (int v = 0; v < h; ++v)
                    for (int u = 0; u < w; ++u)
                        if (mask[static_cast<std::size_t>(v * w + u)]) best = std::min(best, std::max(std::abs(u - x), std::abs(v - y)));
                ASSERT_EQ(distance[static_cast<std::size_t>(y * w + x)], best) << "trial " << trial << " at " << x << "," << y;
            }
    }
}

TEST(BlobMeasure, MaskDeepInteriorFringeAndRing) {
    const OneMarker m = one_marker(60.3, 50.6, 9.0);
    const int fringe = 2;
    const BlobWindow win = blob_window(m.component, fringe, m.image.cols, m.image.rows);
    MeasureWorkspace ws;
    paint_component_mask(m.runs, m.run_order, m.component, win, ws.mask);
    long painted = 0;
    for (auto v : ws.mask) painted += v;
    EXPECT_EQ(painted, m.component.count);
    chessboard_distance(ws.mask, win.w, win.h, ws.distance);
    CoverageSums sums;
    const long deep = split_window(m.image, *shared_lut(), win, fringe, ws, sums);
    long deep_expected = 0, fringe_expected = 0, ring_expected = 0;
    for (int y = 0; y < win.h; ++y)
        for (int x = 0; x < win.w; ++x) {
            const int i = y * win.w + x;
            const auto in = [&](int u, int v) {
                return u >= 0 && v >= 0 && u < win.w && v < win.h && ws.mask[static_cast<std::size_t>(v * win.w + u)] != 0;
            };
            bool all = x > 0 && y > 0 && x + 1 < win.w && y + 1 < win.h;
            for (int dy = -1; dy <= 1 && all; ++dy)
                for (int dx = -1; dx <= 1; ++dx) all = all && in(x + dx, y + dy);
            const int d = ws.distance[static_cast<std::size_t>(i)];
            if (d == 0 && all) {
                ++deep_expected;
                EXPECT_EQ(ws.mask[static_cast<std::size_t>(i)], 2);
            } else if (d <= fringe) {
                ++fringe_expected;
            } else if (d <= fringe + 2) {
                ++ring_expected;  // grey background: no class accepts it
            }
        }
    EXPECT_EQ(deep, deep_expected);
    EXPECT_EQ(static_cast<long>(ws.fringe.size()), fringe_expected);
    EXPECT_EQ(static_cast<long>(ws.ring.size()), ring_expected);
    EXPECT_DOUBLE_EQ(sums.sw, static_cast<double>(deep));
    EXPECT_GT(deep, 150);  // a disc of radius 9 has about 250 pixels, most of them deep
}

TEST(BlobMeasure, BackgroundPerSideAndContrast) {
    // A background that is one colour on the left of the blob and another on the right.
    MeasureWorkspace ws;
    ClassComponent c;
    c.x0 = 4;
    c.x1 = 8;
    c.y0 = 4;
    c.y1 = 8;
    const BlobWindow win = blob_window(c, 2, 100, 100);
    for (int y = 0; y < win.h; ++y)
        for (int x = 0; x < win.w; ++x)
            if (x < 2 || y < 2 || x >= win.w - 2 || y >= win.h - 2)
                ws.ring.push_back({float(x), float(y), x < win.w / 2 ? 10.0f : -10.0f, 0.0f});
    estimate_background(c, win, 2, ws);
    ASSERT_TRUE(ws.background.usable);
    EXPECT_NEAR(std::abs(ws.background.median.x()), 10.0f, 1e-6);
    // Noise: the mean distance from the median, 20 for the other side's half of the ring.
    EXPECT_NEAR(ws.background.noise, 10.0f, 2.0f);
    // Straight left and straight right of the centre, the bins hold their side's colour.
    EXPECT_FLOAT_EQ(ws.background.at((win.h / 2) * win.w + 0, win.w).x(), 10.0f);
    EXPECT_FLOAT_EQ(ws.background.at((win.h / 2) * win.w + win.w - 1, win.w).x(), -10.0f);
    // No fringe or too small a ring: not usable.
    estimate_background(c, win, 0, ws);
    EXPECT_FALSE(ws.background.usable);
    ws.ring.resize(7);
    estimate_background(c, win, 2, ws);
    EXPECT_FALSE(ws.background.usable);

    // A marker on grey stands out; the same test against a background of its own colour fails.
    const OneMarker m = one_marker(60, 50, 8.0, 3, 2.0);
    const BlobWindow mw = blob_window(m.component, 2, m.image.cols, m.image.rows);
    MeasureWorkspace mws;
    paint_component_mask(m.runs, m.run_order, m.component, mw, mws.mask);
    chessboard_distance(mws.mask, mw.w, mw.h, mws.distance);
    CoverageSums sums;
    split_window(m.image, *shared_lut(), mw, 2, mws, sums);
    estimate_background(m.component, mw, 2, mws);
    ASSERT_TRUE(mws.background.usable);
    EXPECT_TRUE(stands_out(m.image, mw, mws, 15.0));
    // Against a background of the blob's own mean colour there is no contrast at all.
    Eigen::Vector2f own = Eigen::Vector2f::Zero();
    int count = 0;
    for (int i = 0; i < mw.size(); ++i)
        if (mws.mask[static_cast<std::size_t>(i)]) {
            own += opponent_chroma(mw.pixel(m.image, i));
            ++count;
        }
    own /= float(count);
    for (auto& b : mws.background.bin_q) b = Eigen::Vector3f(own.x(), own.y(), 1.0f);
    EXPECT_FALSE(stands_out(m.image, mw, mws, 15.0));
}

// Runs every step on one component, as the detector does.
struct Measured {
    BlobWindow window;
    MeasureWorkspace ws;
    CoverageSums sums;
    CoverageShape shape;
};

Measured measure_all(const OneMarker& m, int fringe = 2) {
    Measured r;
    r.window = blob_window(m.component, fringe, m.image.cols, m.image.rows);
    paint_component_mask(m.runs, m.run_order, m.component, r.window, r.ws.mask);
    chessboard_distance(r.ws.mask, r.window.w, r.window.h, r.ws.distance);
    const long deep = split_window(m.image, *shared_lut(), r.window, fringe, r.ws, r.sums);
    estimate_background(m.component, r.window, fringe, r.ws);
    spread_reference_colour(m.image, r.window, fringe, deep, r.ws);
    weigh_fringe(m.image, *shared_lut(), r.window, r.ws, r.sums);
    r.shape = coverage_shape(r.sums);
    return r;
}

TEST(BlobMeasure, ReferenceColourAndFringeCoverageGiveTheExactCentreAndArea) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 12; ++trial) {
        // Radii from 6 px: below that the shaded ball's dark side leaves the colour class, which
        // the detector tests cover.
        const double r = 6.0 + 6.0 * u(rng);
        const OneMarker m = one_marker(40 + 40 * u(rng), 35 + 30 * u(rng), r, 10 + trial);
        const Measured got = measure_all(m);
        // Every fringe pixel got a reference colour of the marker's hue (shading scales the
        // opponent colour, it does not turn it).
        const Eigen::Vector2f own = opponent_chroma(m.image.ptr<std::uint8_t>(static_cast<int>(std::lround(m.truth.centre_px.y()))) +
                                                    3 * static_cast<int>(std::lround(m.truth.centre_px.x())));
        for (const int i : got.ws.fringe) {
            ASSERT_TRUE(got.ws.known[static_cast<std::size_t>(i)]) << "trial " << trial;
            EXPECT_GT(got.ws.reference[static_cast<std::size_t>(i)].normalized().dot(own.normalized()), 0.97f) << "trial " << trial;
        }
        // Coverage-weighted: within the detector tests' 0.2 px of the exact centre, and the area
        // within a few percent.
        EXPECT_LT((got.shape.centre - m.truth.centre_px).norm(), 0.2) << "radius " << r;
        EXPECT_NEAR(got.shape.weight, m.truth.visible_area_px, 0.08 * m.truth.visible_area_px) << "radius " << r;
        EXPECT_GT(got.shape.roundness, 0.9);
        EXPECT_NEAR(got.shape.fill, 1.0, 0.1);
    }
}

TEST(BlobMeasure, ShapeOfGeneratedCoverage) {
    // An axis-aligned filled ellipse with semi-axes a, b: roundness b / a, fill 1.
    for (const auto& [a, b] : std::vector<std::pair<double, double>>{{10, 10}, {12, 6}, {20, 5}}) {
        CoverageSums s;
        for (int y = -30; y <= 30; ++y)
            for (int x = -30; x <= 30; ++x)
                if ((x / a) * (x / a) + (y / b) * (y / b) <= 1.0) s.add(100 + x, 50 + y, 1.0);
        const CoverageShape shape = coverage_shape(s);
        EXPECT_NEAR(shape.centre.x(), 100, 1e-9);
        EXPECT_NEAR(shape.centre.y(), 50, 1e-9);
        EXPECT_NEAR(shape.roundness, b / a, 0.05 * b / a) << a << " x " << b;
        EXPECT_NEAR(shape.fill, 1.0, 0.05);
    }
    EXPECT_EQ(coverage_shape(CoverageSums{}).weight, 0.0);
}

TEST(BlobMeasure, PartialDiscBehindAnOccluder) {
    // A grey bar over the left third of a marker: the centroid moves right, the circle through
    // the visible outline does not.
    SyntheticBody bar;
    bar.centre_px = {52.0, 50.0};
    bar.semi_axes_px = {4.0, 40.0};
    bar.srgb = {150, 150, 150};
    const OneMarker m = one_marker(60.0, 50.0, 10.0, 2, 0.0, {bar});
    Measured got = measure_all(m);
    EXPECT_GT(got.shape.centre.x() - 60.0, 1.0);  // pulled towards what shows
    const PartialDisc disc = recover_partial_disc(got.window, got.shape, 3, got.ws);
    ASSERT_TRUE(disc.ok);
    EXPECT_LT((disc.centre - Eigen::Vector2d(60.0, 50.0)).norm(), 0.5);
    EXPECT_NEAR(disc.radius, 10.0, 0.5);
    EXPECT_LT(disc.visible_fraction, 0.9);
    // A whole marker shows no hidden part.
    const OneMarker whole = one_marker(60.0, 50.0, 10.0, 2);
    Measured all = measure_all(whole);
    EXPECT_FALSE(recover_partial_disc(all.window, all.shape, 3, all.ws).ok);
}

TEST(BlobMeasure, ConfidenceFallsWithShapeSizeAndBorder) {
    CoverageShape round;
    round.roundness = 1.0;
    round.fill = 1.0;
    EXPECT_DOUBLE_EQ(marker_confidence(round, 100, 4.0, false), 1.0);
    EXPECT_DOUBLE_EQ(marker_confidence(round, 100, 4.0, true), 0.5);
    EXPECT_DOUBLE_EQ(marker_confidence(round, 8, 4.0, false), 0.5);  // half of 4 x min_area
    CoverageShape oval = round;
    oval.roundness = 0.6;
    EXPECT_DOUBLE_EQ(marker_confidence(oval, 100, 4.0, false), 0.6);
    CoverageShape hollow = round;
    hollow.fill = 0.6;  // fill score 0.2
    EXPECT_DOUBLE_EQ(marker_confidence(hollow, 100, 4.0, false), 0.6);
}

TEST(BlobMeasure, TheStepsInOrderAreTheDetector) {
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
        const OneMarker m = one_marker(30 + 7.0 * seed, 30 + 5.0 * seed, 4.0 + seed, seed, 2.0);
        MarkerDetector detector(shared_lut());
        const std::vector<Blob> blobs = detector.detect(m.image);
        ASSERT_EQ(blobs.size(), 1u) << "seed " << seed;
        const Measured got = measure_all(m);
        EXPECT_EQ(blobs[0].centre, got.shape.centre) << "seed " << seed;
        EXPECT_EQ(blobs[0].area, got.shape.weight);
        EXPECT_EQ(blobs[0].roundness, got.shape.roundness);
        EXPECT_EQ(blobs[0].confidence, marker_confidence(got.shape, m.component.count, DetectorOptions{}.min_area, false));
    }
}

}  // namespace
