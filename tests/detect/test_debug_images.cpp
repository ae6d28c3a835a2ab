// --debug-frames pictures: written, readable, showing masks and centres.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "detector_fixture.hpp"
#include "huecap/detect/debug_images.hpp"
#include "huecap/error.hpp"
#include "support/test_support.hpp"

using namespace huecap;

TEST(DebugImages, WritesClassMaskAndCentres) {
    MarkerDetector detector(huecap::test::shared_lut());
    const auto spec = random_marker_scene(huecap::test::shipped_colours(), 320, 240, 5);
    const cv::Mat image = render_synthetic_markers(spec);
    const auto blobs = detector.detect(image);
    ASSERT_FALSE(blobs.empty());
    const auto dir = huecap::test::scratch_dir("debug_images") / "frames";
    write_detection_debug_images(dir, "frame_000001", image, blobs, detector);
    const cv::Mat mask = cv::imread((dir / "frame_000001_classes.png").string());
    const cv::Mat centres = cv::imread((dir / "frame_000001_centres.png").string());
    ASSERT_EQ(mask.size(), image.size());
    ASSERT_EQ(centres.size(), image.size());
    // The mask shows each whole blob's centre pixel in its class's display colour (a partly
    // hidden or clipped marker's centre is its whole disc's, which may lie outside what shows).
    int checked = 0;
    for (const Blob& b : blobs) {
        if (b.area < 20 || b.clipped || b.visible_fraction < 1.0) continue;
        ++checked;
        const auto& d = detector.classes()[b.colour_class].display_srgb;
        const cv::Vec3b p = mask.at<cv::Vec3b>(static_cast<int>(std::lround(b.centre.y())), static_cast<int>(std::lround(b.centre.x())));
        EXPECT_EQ(p, cv::Vec3b(d[2], d[1], d[0]));
    }
    EXPECT_GT(checked, 5);
    EXPECT_GT(cv::norm(centres, image, cv::NORM_L1), 0.0);  // something was drawn
    EXPECT_THROW(write_detection_debug_images("/proc/huecap_cannot_write_here", "x", image, blobs, detector), Error);
}
