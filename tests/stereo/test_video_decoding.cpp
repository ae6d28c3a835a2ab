// Camera video keeps colour at half resolution (4:2:0). Markers are found by colour, so how the
// decoder brings colour back to full resolution moves their centres: huecap decodes through
// ffmpeg with interpolated colour. A take of known markers is encoded to H.264 yuv420p, read back
// through open_frame_source and through OpenCV's own decoder, and the detector's centres are
// compared with the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "huecap/detect/marker_detector.hpp"
#include "huecap/error.hpp"
#include "huecap/detect/synthetic_markers.hpp"
#include "huecap/stereo/frame_source.hpp"
#include "support/test_support.hpp"

using namespace huecap;

namespace {

// Both cameras' videos shift colour the same way (where the codec sites its colour samples), so
// what moves a triangulated marker is the scatter of the centre errors about their mean.
struct CentreErrors {
    int frames = 0, matched = 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double sum_sq = 0;
    Eigen::Vector2d offset() const { return sum / std::max(1, matched); }
    double scatter() const { return matched ? std::sqrt(std::max(0.0, sum_sq / matched - offset().squaredNorm())) : 1e9; }
};

void score(MarkerDetector& detector, const cv::Mat& frame, const std::vector<SyntheticMarkerTruth>& truth, CentreErrors& e) {
    ++e.frames;
    for (const Blob& b : detector.detect(frame)) {
        for (const auto& t : truth)
            if (t.colour_class == b.colour_class && !t.clipped && (b.centre - t.centre_px).norm() < 0.5 * t.radius_px) {
                ++e.matched;
                e.sum += b.centre - t.centre_px;
                e.sum_sq += (b.centre - t.centre_px).squaredNorm();
            }
    }
}

}  // namespace

TEST(VideoDecoding, InterpolatedColourKeepsMarkerCentresCloseToTheTruth) {
    if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg is not installed";
    const MarkerColourSet colours = default_marker_colours();
    const auto dir = huecap::test::scratch_dir("video_decoding");
    constexpr int kFrames = 6;
    std::vector<std::vector<SyntheticMarkerTruth>> truth(kFrames);
    for (int f = 0; f < kFrames; ++f) {
        RandomSceneOptions o;
        o.distractors = 0;
        o.edge_markers = 0;
        o.min_radius_px = 5;
        o.max_radius_px = 9;
        const SyntheticImageSpec spec = random_marker_scene(colours, 320, 240, 40 + f, o);
        char name[32];
        std::snprintf(name, sizeof name, "f%02d.png", f);
        ASSERT_TRUE(cv::imwrite((dir / name).string(), render_synthetic_markers(spec, &truth[f])));
    }
    const auto video = dir / "take.mp4";
    const std::string encode = "ffmpeg -nostdin -y -loglevel error -framerate 30 -i " + (dir / "f%02d.png").string() +
                               " -c:v libx264 -crf 12 -pix_fmt yuv420p " + video.string();
    ASSERT_EQ(std::system(encode.c_str()), 0);

    MarkerDetector detector(colours);
    CentreErrors ours, opencv;
    auto source = open_frame_source(video.string());
    EXPECT_EQ(source->frame_count(), kFrames);
    cv::Mat frame;
    for (int f = 0; source->read(frame); ++f) {
        ASSERT_LT(f, kFrames);
        ASSERT_EQ(frame.cols, 320);
        ASSERT_EQ(frame.rows, 240);
        score(detector, frame, truth[f], ours);
    }
    // A source limited to its first frames ends after them.
    auto first_two = open_frame_source(video.string(), 2);
    EXPECT_EQ(first_two->frame_count(), 2);
    int limited = 0;
    while (first_two->read(frame)) ++limited;
    EXPECT_EQ(limited, 2);
    cv::VideoCapture plain(video.string(), cv::CAP_FFMPEG);
    for (int f = 0; f < kFrames && plain.read(frame); ++f) score(detector, frame, truth[f], opencv);

    std::printf("  4:2:0 video, centre error RMS about the common shift: %.3f px through huecap's decoding (%d markers, "
                "shift %.2f %.2f px), %.3f px through OpenCV's (%d, shift %.2f %.2f px)\n", ours.scatter(), ours.matched,
                ours.offset().x(), ours.offset().y(), opencv.scatter(), opencv.matched, opencv.offset().x(), opencv.offset().y());
    EXPECT_EQ(ours.frames, kFrames);
    EXPECT_GT(ours.matched, kFrames * 10);
    EXPECT_LT(ours.scatter(), 0.15);
    EXPECT_LT(ours.scatter(), 0.8 * opencv.scatter());
}

TEST(VideoDecoding, ABrokenVideoIsAnErrorNamingTheFile) {
    const auto dir = huecap::test::scratch_dir("video_decoding_broken");
    const auto video = dir / "broken.mp4";
    std::FILE* f = std::fopen(video.string().c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not a video", f);
    std::fclose(f);
    try {
        auto source = open_frame_source(video.string());
        cv::Mat frame;
        while (source->read(frame)) {
        }
        FAIL() << "no error for a file that is not a video";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("broken.mp4"), std::string::npos) << e.what();
    }
}
