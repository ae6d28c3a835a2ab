// Frames leave the renderer as valid PNGs and as H.264 MP4 in yuv420p that ffprobe reads back
// with the frame count and size written.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "huecap/error.hpp"
#include "huecap/render/frame_output.hpp"
#include "huecap/render/renderer.hpp"
#include "support/test_support.hpp"

namespace {

using namespace huecap;
using namespace huecap::render;
namespace fs = std::filesystem;

cv::Mat frame(int i, int w, int h) {
    Renderer renderer;
    Scene scene;
    scene.spheres.push_back({{0.1 * i, 1, 0}, 0.2, Colour(0.9f, 0.2f, 0.1f), true});
    return renderer.render(scene, look_at({0, 1.5, 4}, {0, 1, 0}, 45, w, h));
}

TEST(FrameOutput, PngRoundTripsExactly) {
    const fs::path dir = huecap::test::scratch_dir("render_png");
    const cv::Mat image = frame(0, 96, 64);
    const fs::path path = dir / numbered_name("frame_", 7, 6, ".png");
    EXPECT_EQ(path.filename(), "frame_000007.png");
    write_image(image, path);
    const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
    EXPECT_EQ(fs::directory_iterator(dir)->path(), path);  // no temporary left behind
}

TEST(FrameOutput, Mp4DecodesWithFrameCountSizeAndYuv420p) {
    const fs::path dir = huecap::test::scratch_dir("render_mp4");
    const fs::path path = dir / "clip.mp4";
    {
        VideoFileWriter video(path, 96, 64, {25.0, 20, "ultrafast"});
        Renderer renderer;
        for (int i = 0; i < 12; ++i) {
            Scene scene;
            scene.spheres.push_back({{0.1 * i, 1, 0}, 0.2, Colour(0.9f, 0.2f, 0.1f), true});
            video.write(renderer.render(scene, look_at({0, 1.5, 4}, {0, 1, 0}, 45, 96, 64)));
        }
        EXPECT_FALSE(fs::exists(path));  // appears only when complete
        video.close();
    }
    const auto probe = huecap::test::run_command(
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
        "stream=codec_name,width,height,pix_fmt,nb_read_frames -of default=nw=1 " +
        huecap::test::shell_quote(path.string()));
    ASSERT_EQ(probe.exit_code, 0) << probe.output;
    EXPECT_NE(probe.output.find("codec_name=h264"), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("width=96"), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("height=64"), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("pix_fmt=yuv420p"), std::string::npos) << probe.output;
    EXPECT_NE(probe.output.find("nb_read_frames=12"), std::string::npos) << probe.output;
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1);
}

TEST(FrameOutput, UnfinishedVideoLeavesNothingAndBadSizesAreRefused) {
    const fs::path dir = huecap::test::scratch_dir("render_mp4_bad");
    EXPECT_THROW(VideoFileWriter(dir / "odd.mp4", 95, 64), Error);
    {
        VideoFileWriter video(dir / "abandoned.mp4", 64, 48);
        video.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
        EXPECT_THROW(video.write(cv::Mat(40, 64, CV_8UC3)), Error);
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(FrameOutput, ContactSheetTilesImages) {
    std::vector<cv::Mat> images;
    for (int i = 0; i < 5; ++i) images.push_back(cv::Mat(60, 80, CV_8UC3, cv::Scalar(40 * i, 0, 0)));
    const cv::Mat sheet = contact_sheet(images, 3, 40);
    EXPECT_EQ(sheet.cols, 120);
    EXPECT_EQ(sheet.rows, 60);
    EXPECT_EQ(sheet.at<cv::Vec3b>(45, 45)[0], 160);  // fifth image, second row, second column
    EXPECT_EQ(sheet.at<cv::Vec3b>(45, 100), cv::Vec3b(255, 255, 255));
}

}  // namespace
