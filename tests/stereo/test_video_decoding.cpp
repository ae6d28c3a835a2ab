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
#include "huecap/stereo/yuv420_colour_tiles.hpp"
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

TEST(VideoDecoding, DetectingInTheColourTilesOnlyFindsTheBlobsOfTheWholeFrame) {
    // Capture converts and scans a video frame only in the tiles that may hold marker colour and
    // the pixels within reach of the blob measurement (fringe + 2): the blobs must be those of
    // the whole frame, to the last bit, on scenes with distractors, markers cut by the border,
    // of many sizes, for several fringes.
    if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg is not installed";
    const MarkerColourSet colours = default_marker_colours();
    const auto dir = huecap::test::scratch_dir("video_colour_tiles");
    constexpr int kFrames = 8;
    for (int f = 0; f < kFrames; ++f) {
        RandomSceneOptions o;
        o.distractors = 2 + f % 4;
        o.edge_markers = f % 3;
        o.min_radius_px = 2 + f % 3;
        o.max_radius_px = 6 + 2 * f;
        const SyntheticImageSpec spec = random_marker_scene(colours, 336, 208, 70 + f, o);  // 21 x 13 tiles
        char name[32];
        std::snprintf(name, sizeof name, "f%02d.png", f);
        ASSERT_TRUE(cv::imwrite((dir / name).string(), render_synthetic_markers(spec)));
    }
    const auto video = dir / "take.mp4";
    const std::string encode = "ffmpeg -nostdin -y -loglevel error -framerate 30 -i " + (dir / "f%02d.png").string() +
                               " -c:v libx264 -crf 20 -pix_fmt yuv420p " + video.string();
    ASSERT_EQ(std::system(encode.c_str()), 0);

    for (const int fringe : {2, 5, 8}) {
        SCOPED_TRACE("fringe " + std::to_string(fringe));
        DetectorOptions options;
        options.fringe_px = fringe;
        MarkerDetector whole_detector(colours, options), tile_detector(whole_detector.shared_lut(), options);
        const MarkerClassLut::ChromaBound& bound = whole_detector.lut().marker_chroma_bound();
        auto whole = open_frame_source(video.string()), planar = open_frame_source(video.string());
        cv::Mat bgr;
        CameraFrame frame;
        Yuv420Scratch scratch;
        ImageTiles colour, around;
        int frames = 0;
        std::size_t blobs = 0, flagged = 0, converted = 0, tiles = 0;
        while (whole->read(bgr)) {
            ASSERT_TRUE(planar->read_frame(frame));
            ASSERT_TRUE(frame.planar);
            yuv420_colour_tiles(frame.planes(), bound.shift, bound.offset, colour, scratch);
            colour.around(frame.width, frame.height, fringe + 2, CameraFrame::kConvertTile, around);
            frame.convert(around, scratch);
            std::vector<Blob> from_tiles;
            tile_detector.detect(frame.bgr, colour, from_tiles);
            const std::vector<Blob> expected = whole_detector.detect(bgr);
            ASSERT_EQ(from_tiles.size(), expected.size()) << "frame " << frames;
            for (std::size_t i = 0; i < expected.size(); ++i) {
                EXPECT_EQ(from_tiles[i].centre, expected[i].centre) << "frame " << frames << " blob " << i;
                EXPECT_EQ(from_tiles[i].colour_class, expected[i].colour_class);
                EXPECT_EQ(from_tiles[i].area, expected[i].area);
                EXPECT_EQ(from_tiles[i].radius, expected[i].radius);
                EXPECT_EQ(from_tiles[i].confidence, expected[i].confidence);
            }
            // The rest of the frame, converted on demand, is the whole conversion.
            EXPECT_EQ(cv::norm(frame.whole_bgr(scratch), bgr, cv::NORM_INF), 0.0) << "frame " << frames;
            ++frames;
            blobs += expected.size();
            flagged += static_cast<std::size_t>(std::count(colour.flags.begin(), colour.flags.end(), 1)) * 4;
            converted += static_cast<std::size_t>(std::count(around.flags.begin(), around.flags.end(), 1));
            tiles += around.flags.size();
        }
        EXPECT_FALSE(planar->read_frame(frame));
        EXPECT_EQ(frames, kFrames);
        EXPECT_GT(blobs, static_cast<std::size_t>(kFrames * 5));
        std::printf("  fringe %d: %zu blobs in %d frames, identical; %.0f%% of the frame scanned, %.0f%% converted\n", fringe,
                    blobs, frames, 100.0 * flagged / tiles, 100.0 * converted / tiles);
    }
}
