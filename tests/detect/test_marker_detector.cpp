// The detector on synthetic images with exact ground truth: shaded spheres of the six marker
// colours (30%..100% brightness across each), sigma-3 noise, markers across the image border,
// distractors of similar but wrong hue, grey and skin-coloured bodies and a dark shadow.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <opencv2/imgproc.hpp>

#include "detector_fixture.hpp"
#include "huecap/detect/class_runs.hpp"
#include "huecap/error.hpp"

// Counts heap allocations while armed, to show that a per-frame call allocates nothing.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
// The replacements pair malloc with free throughout; GCC cannot see that.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace huecap;
using huecap::test::match_blobs;
using huecap::test::shared_lut;
using huecap::test::shipped_colours;

namespace {

struct Scores {
    long truth_markers = 0, found = 0, false_markers = 0;
    long measured = 0;  // unclipped, radius >= 5 px
    double max_error = 0, sum_error = 0;
    long small_measured = 0;
    double small_max_error = 0;
};

void score(const std::vector<Blob>& blobs, const std::vector<SyntheticMarkerTruth>& truth, double radius_factor,
           Scores& s) {
    std::vector<int> hit;
    const auto matches = match_blobs(blobs, truth, radius_factor, &hit);
    for (size_t t = 0; t < truth.size(); ++t) {
        if (truth[t].colour_class < 0) continue;
        ++s.truth_markers;
        if (hit[t] < 0) continue;
        ++s.found;
        if (truth[t].clipped) continue;
        const double e = matches[hit[t]].error_px;
        if (truth[t].radius_px >= 5.0) {
            ++s.measured;
            s.sum_error += e;
            s.max_error = std::max(s.max_error, e);
        } else {
            ++s.small_measured;
            s.small_max_error = std::max(s.small_max_error, e);
        }
    }
    for (const auto& m : matches) s.false_markers += m.truth < 0;
}

constexpr int kImages = 24;

}  // namespace

TEST(MarkerDetector, FindsShadedSpheresWithSubPixelCentres) {
    MarkerDetector detector(shared_lut());
    Scores s;
    std::vector<SyntheticMarkerTruth> truth;
    std::vector<Blob> blobs;
    long clipped_markers = 0, clipped_found_flagged = 0;
    for (int i = 0; i < kImages; ++i) {
        const auto spec = random_marker_scene(shipped_colours(), 640, 480, 100 + i);
        const cv::Mat image = render_synthetic_markers(spec, &truth);
        detector.detect(image, blobs);
        score(blobs, truth, 0.5, s);
        std::vector<int> hit;
        match_blobs(blobs, truth, 0.5, &hit);
        for (size_t t = 0; t < truth.size(); ++t)
            if (truth[t].colour_class >= 0 && truth[t].clipped) {
                ++clipped_markers;
                clipped_found_flagged += hit[t] >= 0 && blobs[hit[t]].clipped;
            }
    }
    const double recall = static_cast<double>(s.found) / s.truth_markers;
    std::printf("  components: %ld/%ld markers (recall %.4f), %ld false; centre error r>=5 px: mean %.4f max %.4f px "
                "over %ld; r<5 px: max %.4f over %ld; %ld/%ld border markers found and flagged clipped\n",
                s.found, s.truth_markers, recall, s.false_markers, s.sum_error / s.measured, s.max_error, s.measured,
                s.small_max_error, s.small_measured, clipped_found_flagged, clipped_markers);
    EXPECT_GE(recall, 0.99);
    EXPECT_EQ(s.false_markers, 0);
    EXPECT_GT(s.measured, 150);
    EXPECT_LT(s.max_error, 0.2);
    EXPECT_GT(clipped_markers, 20);
    EXPECT_EQ(clipped_found_flagged, clipped_markers);
}

TEST(MarkerDetector, PaperMarkerTableFindsTheSameMarkersMoreCoarsely) {
    DetectorOptions paper;
    paper.centres = CentreMethod::paper;
    // d_thr: above the largest marker diameter (28 px), below the spacing of the scene's markers.
    paper.paper_distance_threshold_px = 40.0;
    MarkerDetector paper_detector(shared_lut(), paper);
    MarkerDetector default_detector(shared_lut());
    Scores s, d;
    std::vector<SyntheticMarkerTruth> truth;
    std::vector<Blob> blobs;
    for (int i = 0; i < kImages / 2; ++i) {
        const auto spec = random_marker_scene(shipped_colours(), 640, 480, 100 + i);
        const cv::Mat image = render_synthetic_markers(spec, &truth);
        // The eq. 9 running average ends near the blob's last rows: match within 1.5 radii.
        paper_detector.detect(image, blobs);
        score(blobs, truth, 1.5, s);
        default_detector.detect(image, blobs);
        score(blobs, truth, 1.5, d);
    }
    std::printf("  paper marker table: %ld/%ld markers (default found %ld), %ld unmatched entries; centre error "
                "r>=5 px: mean %.3f max %.3f px (default: mean %.4f max %.4f)\n",
                s.found, s.truth_markers, d.found, s.false_markers, s.sum_error / s.measured, s.max_error,
                d.sum_error / d.measured, d.max_error);
    EXPECT_GE(static_cast<double>(s.found) / d.found, 0.97);
    // Its running average (eq. 9) lands near the last rows scanned: a coarser centre.
    EXPECT_GT(s.sum_error / s.measured, 3.0 * d.sum_error / d.measured);
}

TEST(MarkerDetector, IgnoresNeutralAndSkinBodiesAndShadows) {
    MarkerDetector detector(shared_lut());
    RandomSceneOptions none;
    none.markers = 0;
    none.distractors = 0;
    none.edge_markers = 0;
    for (int i = 0; i < 6; ++i) {
        auto spec = random_marker_scene(shipped_colours(), 640, 480, 500 + i, none);
        spec.noise_sigma = 3.0 + 0.5 * i;  // sigma 3 (the brief) up to 5.5
        EXPECT_TRUE(detector.detect(render_synthetic_markers(spec)).empty()) << "sigma " << spec.noise_sigma;
    }
}

TEST(MarkerDetector, DisplayColoursAreFoundFromFullToThirtyPercentBrightness) {
    const auto& set = shipped_colours();
    MarkerDetector detector(shared_lut());
    for (size_t k = 0; k < set.classes.size(); ++k) {
        for (double brightness : {1.0, 0.6, 0.3}) {
            cv::Mat image(60, 60, CV_8UC3, cv::Scalar(128, 128, 128));
            const auto& c = set.classes[k].display_srgb;
            cv::circle(image, {30, 30}, 8,
                       cv::Scalar(c[2] * brightness, c[1] * brightness, c[0] * brightness), cv::FILLED);
            const auto blobs = detector.detect(image);
            ASSERT_EQ(blobs.size(), 1u) << set.classes[k].name << " at " << brightness;
            EXPECT_EQ(blobs[0].colour_class, static_cast<int>(k));
            EXPECT_NEAR(blobs[0].centre.x(), 30.0, 0.05);
            EXPECT_NEAR(blobs[0].centre.y(), 30.0, 0.05);
            EXPECT_GT(blobs[0].confidence, 0.8);
        }
    }
}

TEST(MarkerDetector, RejectsElongatedAndTinyShapes) {
    MarkerDetector detector(shared_lut());
    cv::Mat image(100, 200, CV_8UC3, cv::Scalar(128, 128, 128));
    const auto& red = shipped_colours().classes[0].display_srgb;
    const cv::Scalar bgr(red[2], red[1], red[0]);
    cv::rectangle(image, {20, 40}, {120, 43}, bgr, cv::FILLED);  // a stripe, roundness ~0.04
    image.at<cv::Vec3b>(80, 180) = cv::Vec3b(red[2], red[1], red[0]);  // one pixel
    cv::circle(image, {160, 30}, 6, bgr, cv::FILLED);
    const auto blobs = detector.detect(image);
    ASSERT_EQ(blobs.size(), 1u);
    EXPECT_NEAR(blobs[0].centre.x(), 160.0, 0.05);
    EXPECT_GT(blobs[0].roundness, 0.9);
}

TEST(MarkerDetector, PerFrameCallsDoNotAllocate) {
    const auto spec = random_marker_scene(shipped_colours(), 640, 480, 7);
    const cv::Mat image = render_synthetic_markers(spec);
    for (CentreMethod method : {CentreMethod::components, CentreMethod::paper}) {
        DetectorOptions options;
        options.centres = method;
        MarkerDetector detector(shared_lut(), options);
        std::vector<Blob> blobs;
        detector.detect(image, blobs);  // buffers grow here
        const size_t found = blobs.size();
        g_allocations = 0;
        g_counting = true;
        detector.detect(image, blobs);
        detector.detect(image, blobs);
        g_counting = false;
        EXPECT_EQ(g_allocations.load(), 0) << centre_method_name(method);
        EXPECT_EQ(blobs.size(), found);
        EXPECT_GT(found, 10u);
    }
}

TEST(MarkerDetector, RefusesImagesThatAreNotEightBitBgr) {
    MarkerDetector detector(shared_lut());
    EXPECT_THROW(detector.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), Error);
    EXPECT_THROW(detector.detect(cv::Mat(10, 10, CV_16UC3, cv::Scalar(0))), Error);
    EXPECT_THROW(detector.detect(cv::Mat()), Error);
    auto no_codes = std::make_shared<const MarkerClassLut>(shipped_colours().classes, shipped_colours().model, false);
    DetectorOptions paper;
    paper.centres = CentreMethod::paper;
    EXPECT_THROW(MarkerDetector(no_codes, paper), Error);
    EXPECT_THROW(centre_method_by_name("kmeans"), Error);
}

TEST(MarkerDetector, ClassRunsMatchThePerPixelTable) {
    // The SIMD skip never drops a marker pixel: runs rebuilt into a mask equal the table per pixel.
    const auto spec = random_marker_scene(shipped_colours(), 333, 211, 11);  // odd width: scalar tail too
    const cv::Mat image = render_synthetic_markers(spec);
    cv::Mat direct;
    classify_pixels(image, *shared_lut(), direct);
    std::vector<ClassRun> runs;
    std::vector<int> first;
    extract_class_runs(image, *shared_lut(), 0, image.rows, runs, first);
    cv::Mat from_runs(image.rows, image.cols, CV_8UC1, cv::Scalar(MarkerClassLut::kNoClass));
    for (const auto& r : runs)
        for (int x = r.x0; x < r.x1; ++x) from_runs.at<std::uint8_t>(r.y, x) = static_cast<std::uint8_t>(r.colour_class);
    EXPECT_EQ(cv::countNonZero(direct != from_runs), 0);
    EXPECT_GT(runs.size(), 50u);
    // And the table per pixel equals the colour computation itself.
    const PixelColourAnalyser analyser(shipped_colours().model);
    for (int y = 0; y < image.rows; y += 3)
        for (int x = 0; x < image.cols; x += 3) {
            const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
            const int k = marker_class_of(shipped_colours().classes, analyser.analyse(p[2], p[1], p[0]));
            ASSERT_EQ(direct.at<std::uint8_t>(y, x), k < 0 ? MarkerClassLut::kNoClass : k);
        }
}

// A blob less round than one marker (min_roundness) that the merged split does not separate is
// same-colour markers merged (a head and neck one above the other): kept as merged, at its
// visible centroid, down to min_merged_roundness; flatter ones are dropped, and with
// min_merged_roundness at min_roundness all of them are, as before. Rectangles 20 px high and
// 36-70 long, each judged by the roundness a detector keeping every merged blob measures.
TEST(MarkerDetector, KeepsBlobsTooFlatForOneMarkerAsMerged) {
    const auto& red = shipped_colours().classes[0].display_srgb;
    const cv::Scalar bgr(red[2], red[1], red[0]);
    DetectorOptions off, all;
    off.min_merged_roundness = off.min_roundness;
    all.min_merged_roundness = 0;
    MarkerDetector detector(shared_lut()), detector_off(shared_lut(), off), detector_all(shared_lut(), all);
    const double gate = detector.options().min_merged_roundness;
    int kept = 0, dropped = 0;
    for (int length = 36; length <= 70; ++length) {
        cv::Mat image(100, 120, CV_8UC3, cv::Scalar(128, 128, 128));
        const int height = 20, x0 = 15, y0 = 40;
        cv::rectangle(image, {x0, y0}, {x0 + length - 1, y0 + height - 1}, bgr, cv::FILLED);
        SCOPED_TRACE("length " + std::to_string(length));
        const auto measured = detector_all.detect(image);
        ASSERT_EQ(measured.size(), 1u);
        const double roundness = measured[0].roundness;
        if (roundness >= detector.options().min_roundness) continue;  // one marker's roundness
        ASSERT_TRUE(measured[0].merged);
        EXPECT_TRUE(detector_off.detect(image).empty());
        const auto blobs = detector.detect(image);
        if (roundness < gate) {
            EXPECT_TRUE(blobs.empty());
            ++dropped;
            continue;
        }
        ASSERT_EQ(blobs.size(), 1u);
        EXPECT_TRUE(blobs[0].merged);
        EXPECT_FALSE(blobs[0].split);
        EXPECT_NEAR(blobs[0].centre.x(), x0 + 0.5 * (length - 1), 0.2);
        EXPECT_NEAR(blobs[0].centre.y(), y0 + 0.5 * (height - 1), 0.2);
        ++kept;
    }
    EXPECT_GE(kept, 1);
    EXPECT_GE(dropped, 10);
    // A round marker is never merged.
    cv::Mat image(60, 60, CV_8UC3, cv::Scalar(128, 128, 128));
    cv::circle(image, {30, 30}, 7, bgr, cv::FILLED);
    const auto blobs = detector.detect(image);
    ASSERT_EQ(blobs.size(), 1u);
    EXPECT_FALSE(blobs[0].merged);
}
