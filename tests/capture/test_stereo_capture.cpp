// The capture layer: the chain it runs is the detector and the capture session, step for step;
// frames read from two sources give what the same frames handed over in memory give; its
// per-marker report agrees with the sequence it returns; bad input is refused by name.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "../track/synthetic_walk.hpp"
#include "huecap/capture/debug_frames.hpp"
#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/synthetic_markers.hpp"
#include "huecap/error.hpp"
#include "huecap/stereo/link.hpp"
#include "support/test_support.hpp"

namespace {

using namespace huecap;

const MarkerColourSet& colours() {
    static const MarkerColourSet set = default_marker_colours();
    return set;
}

std::shared_ptr<const MarkerClassLut> lut() {
    static const auto table = MarkerDetector(colours()).shared_lut();
    return table;
}

struct StereoImages {
    cv::Mat left, right;
};

// Twelve markers (two of each class) 4-5 m in front of the paper's rig, one layout with a
// little motion per frame and fresh sensor noise: both views drawn through the rig's cameras.
StereoImages stereo_frame(const StereoRig& rig, int frame) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double f = rig.focal_px(), b = rig.baseline_m() * 1000.0;
    SyntheticImageSpec left;
    left.width = rig.width();
    left.height = rig.height();
    left.focal_px = f;
    left.principal_px = {(left.width - 1) / 2.0, (left.height - 1) / 2.0};
    left.seed = 2 * static_cast<std::uint32_t>(frame) + 1;
    for (int n = 0; n < 12; ++n) {
        SyntheticSphere s;
        const double z = 4000.0 + 1000.0 * u(rng);
        const double x = (-0.4 + 0.8 * ((n % 4) + 0.5) / 4) * left.width * z / f;
        const double y = (-0.35 + 0.7 * ((n / 4) + 0.5) / 3) * left.height * z / f;
        s.centre_mm = {x + 10.0 * frame, y, z};
        s.radius_mm = 30.0;
        s.colour_class = n % static_cast<int>(colours().classes.size());
        s.srgb = colours().classes[static_cast<std::size_t>(s.colour_class)].display_srgb;
        left.spheres.push_back(s);
    }
    SyntheticImageSpec right = left;
    right.seed = left.seed + 1;
    for (auto& s : left.spheres) s.centre_mm.x() += b / 2;
    for (auto& s : right.spheres) s.centre_mm.x() -= b / 2;
    return {render_synthetic_markers(left), render_synthetic_markers(right)};
}

// A tracker model of the markers frame 0 links, where they are.
TrackerModel model_of_first_frame(const StereoRig& rig) {
    const StereoImages f = stereo_frame(rig, 0);
    MarkerDetector detector(lut());
    TrackerModel model;
    for (const StereoLink& l : link_blobs(rig, detector.detect(f.left), detector.detect(f.right)))
        model.markers.push_back({"m" + std::to_string(model.markers.size()), l.colour_class, l.point.world});
    return model;
}

void expect_same_sequence(const MarkerSequence& a, const MarkerSequence& b) {
    ASSERT_EQ(a.names, b.names);
    ASSERT_EQ(a.frame_count(), b.frame_count());
    for (int f = 0; f < a.frame_count(); ++f)
        for (int m = 0; m < a.marker_count(); ++m) {
            ASSERT_EQ(a.is_missing(f, m), b.is_missing(f, m)) << "frame " << f << " marker " << m;
            if (!a.is_missing(f, m)) {
                EXPECT_EQ(a.at(f, m), b.at(f, m)) << "frame " << f << " marker " << m;
            }
        }
}

constexpr int kFrames = 5;

TEST(StereoCapture, RunsTheDetectorAndTheSessionStepForStep) {
    const StereoRig rig = StereoRig::paper();
    const TrackerModel model = model_of_first_frame(rig);
    ASSERT_GE(model.markers.size(), 10u);
    StereoCaptureOptions options;
    options.session.tracker.rate = 30;
    StereoCapture capture(rig, model, lut(), options);
    MarkerDetector detector(lut());
    CaptureSession session(rig, model, options.session);
    for (int f = 0; f < kFrames; ++f) {
        const StereoImages images = stereo_frame(rig, f);
        const std::vector<Blob> l = detector.detect(images.left), r = detector.detect(images.right);
        session.add_frame(l, r);
        capture.add_frame(images.left, images.right);
        ASSERT_EQ(capture.left_blobs().size(), l.size());
        ASSERT_EQ(capture.right_blobs().size(), r.size());
        for (std::size_t i = 0; i < l.size(); ++i) EXPECT_EQ(capture.left_blobs()[i].centre, l[i].centre);
        EXPECT_EQ(capture.last_links().size(), session.last_links().size());
        EXPECT_EQ(capture.last_frame().point_of_marker, session.last_frame().point_of_marker);
    }
    const CaptureResult result = capture.result();
    expect_same_sequence(result.markers, session.result());
    EXPECT_EQ(result.stats.points, session.stats().points);
    EXPECT_EQ(result.stats.labelled, session.stats().labelled);
    // Markers held nearly still where the model has them: all found.
    EXPECT_EQ(capture.last_frame_found(), static_cast<int>(model.markers.size()));
    EXPECT_TRUE(capture.last_frame_complete());
}

// Image folders of the same frames, the right one a frame longer.
struct TakeFolders {
    std::string left, right;
};

TakeFolders write_take(const StereoRig& rig, const std::string& name, int frames) {
    const auto dir = test::scratch_dir(name);
    std::filesystem::create_directories(dir / "left");
    std::filesystem::create_directories(dir / "right");
    for (int f = 0; f < frames; ++f) {
        const StereoImages images = stereo_frame(rig, f);
        const std::string file = "f" + std::to_string(f + 1) + ".png";
        cv::imwrite((dir / "left" / file).string(), images.left);
        cv::imwrite((dir / "right" / file).string(), images.right);
    }
    cv::imwrite((dir / "right" / ("f" + std::to_string(frames + 1) + ".png")).string(), stereo_frame(rig, frames).right);
    return {(dir / "left").string(), (dir / "right").string()};
}

TEST(StereoCapture, TakeFromTwoSourcesEqualsFramesInMemory) {
    const StereoRig rig = StereoRig::paper();
    const TrackerModel model = model_of_first_frame(rig);
    const TakeFolders take = write_take(rig, "capture_layer_take", kFrames);
    StereoCapture in_memory(rig, model, lut());
    for (int f = 0; f < kFrames; ++f) {
        const StereoImages images = stereo_frame(rig, f);
        in_memory.add_frame(images.left, images.right);
    }
    auto left = open_frame_source(take.left);
    auto right = open_frame_source(take.right);
    EXPECT_EQ(expected_frame_count(*left, *right), kFrames);
    EXPECT_EQ(expected_frame_count(*left, *right, 2), 2);
    EXPECT_EQ(take_frame_rate(0, *left), 0.0);  // images carry no rate
    EXPECT_EQ(take_frame_rate(25, *left), 25.0);
    StereoCapture capture(rig, model, lut());
    std::vector<int> seen;
    const CaptureResult result = capture_take(*left, *right, capture, [&](const CaptureFrameView& frame) {
        seen.push_back(frame.index);
        EXPECT_EQ(frame.capture.frames(), frame.index + 1);
        EXPECT_EQ(frame.left().size(), cv::Size(rig.width(), rig.height()));
    });
    EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4}));
    EXPECT_EQ(result.longer_view, "right");
    expect_same_sequence(result.markers, in_memory.result().markers);
    // PNG is lossless: the same images, the same figures.
    EXPECT_EQ(result.stats.left_blobs, in_memory.stats().left_blobs);
    EXPECT_EQ(result.stats.points, in_memory.stats().points);

    auto left2 = open_frame_source(take.left, 2), right2 = open_frame_source(take.right, 2);
    StereoCapture first_two(rig, model, lut());
    const CaptureResult two = capture_take(*left2, *right2, first_two);
    EXPECT_EQ(two.markers.frame_count(), 2);
    EXPECT_EQ(two.longer_view, "");  // both views end at the limit
}

TEST(StereoCapture, ReportAgreesWithTheSequence) {
    // The walk of the tracker tests as blobs, with a 10-frame occlusion and random dropouts.
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    test::WalkSettings s;
    s.heading_rad = M_PI / 2;
    s.start = {-1.4, 0, -6.0};
    const int frames = 60;
    const auto truth = test::synthetic_walk(frames, s);
    TrackerModel model = test::walk_tracker_model();
    model.markers.push_back({"l_toe", test::blue, {0.09, 0.0, 0.15}});   // optional, never worn
    model.markers.push_back({"r_toe", test::blue, {-0.09, 0.0, 0.15}});  // required, never seen
    StereoCapture capture(rig, model, nullptr, {}, {"l_toe"});
    EXPECT_THROW(capture.detector(), Error);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int f = 0; f < frames; ++f) {
        std::vector<Blob> left, right;
        for (std::size_t m = 0; m < 16; ++m) {
            if ((m == 11 && f >= 20 && f < 30) || (m == 3 && f % 7 == 0) || u(rng) < 0.02) continue;
            const StereoProjection p = project(rig, truth[static_cast<std::size_t>(f)][m]);
            Blob b;
            b.colour_class = test::walk_markers()[m].colour;
            b.area = 30;
            b.confidence = 0.9;
            b.centre = p.left;
            left.push_back(b);
            b.centre = p.right;
            right.push_back(b);
        }
        capture.add_blobs(left, right);
        EXPECT_FALSE(capture.last_frame_complete());  // r_toe is never there
    }
    const CaptureResult r = capture.result();
    ASSERT_EQ(r.markers.marker_count(), 17);  // l_toe left out, r_toe kept (all gaps)
    EXPECT_EQ(r.markers.find("l_toe"), -1);
    ASSERT_EQ(r.report.size(), 17u);
    long found_total = 0;
    for (int m = 0; m < r.markers.marker_count(); ++m) {
        const MarkerCaptureReport& rep = r.report[static_cast<std::size_t>(m)];
        EXPECT_EQ(rep.name, r.markers.names[static_cast<std::size_t>(m)]);
        int found = 0, gaps = 0, longest = 0, run = 0;
        for (int f = 0; f < frames; ++f) {
            const bool missing = r.markers.is_missing(f, m);
            found += !missing;
            gaps += missing && run == 0;
            run = missing ? run + 1 : 0;
            longest = std::max(longest, run);
        }
        EXPECT_EQ(rep.found, found) << rep.name;
        EXPECT_EQ(rep.missing, frames - found) << rep.name;
        EXPECT_EQ(rep.gaps, gaps) << rep.name;
        EXPECT_EQ(rep.longest_gap, longest) << rep.name;
        found_total += found;
    }
    EXPECT_EQ(found_total, r.stats.labelled);
    const MarkerCaptureReport& knee = r.report[static_cast<std::size_t>(r.markers.find("l_knee"))];
    EXPECT_GE(knee.longest_gap, 10);
    const MarkerCaptureReport& toe = r.report.back();
    EXPECT_EQ(toe.name, "r_toe");
    EXPECT_EQ(toe.found, 0);
    EXPECT_EQ(toe.gaps, 1);
    EXPECT_EQ(toe.longest_gap, frames);
    const MarkerCaptureReport& head = r.report[3];
    EXPECT_GE(head.gaps, frames / 7);
}

class NoFrames : public FrameSource {
public:
    bool read(cv::Mat&) override { return false; }
    int frame_count() const override { return 0; }
    double fps() const override { return 0; }
    std::string last_frame_name() const override { return {}; }
};

TEST(StereoCapture, RefusesFramesOfAnotherSizeAndTakesWithoutFrames) {
    const StereoRig rig = StereoRig::paper();
    const TrackerModel model = model_of_first_frame(rig);
    const TakeFolders take = write_take(rig, "capture_layer_sizes", 2);
    cv::Mat small;
    cv::resize(stereo_frame(rig, 1).left, small, cv::Size(320, 240));
    cv::imwrite(take.left + "/f2.png", small);
    auto left = open_frame_source(take.left), right = open_frame_source(take.right);
    StereoCapture capture(rig, model, lut());
    try {
        capture_take(*left, *right, capture);
        FAIL() << "a 320x240 left frame was accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("frame 2"), std::string::npos) << what;
        EXPECT_NE(what.find("f2.png is 320x240"), std::string::npos) << what;
        EXPECT_NE(what.find("right f2.png is 640x480"), std::string::npos) << what;
        EXPECT_NE(what.find("but the rig is 640x480"), std::string::npos) << what;
    }
    EXPECT_THROW(capture.add_frame(small, small), Error);
    NoFrames none_left, none_right;
    StereoCapture empty(rig, model, lut());
    EXPECT_THROW(capture_take(none_left, none_right, empty), Error);
}

TEST(StereoCapture, DebugFramesForTheFirstFrames) {
    const StereoRig rig = StereoRig::paper();
    const TrackerModel model = model_of_first_frame(rig);
    const TakeFolders take = write_take(rig, "capture_layer_debug", 3);
    const auto dir = test::scratch_dir("capture_layer_debug_out");
    std::filesystem::remove_all(dir);
    auto left = open_frame_source(take.left), right = open_frame_source(take.right);
    StereoCapture capture(rig, model, lut());
    DebugFrameWriter debug(dir, 2);
    capture_take(*left, *right, capture, [&](const CaptureFrameView& frame) { debug(frame); });
    EXPECT_EQ(debug.written(), 2);  // every marker found in frame 3: no trouble frame
    for (const char* f : {"frame00001_left_classes.png", "frame00001_right_centres.png", "frame00002_labels.png"})
        EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir / "frame00003_labels.png"));
    const cv::Mat labels = cv::imread((dir / "frame00001_labels.png").string());
    const cv::Mat original = stereo_frame(rig, 0).left;
    ASSERT_EQ(labels.size(), original.size());
    EXPECT_GT(cv::norm(labels, original, cv::NORM_L1), 0.0);  // the labels were drawn
}

}  // namespace
