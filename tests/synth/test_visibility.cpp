// The one count of visible truth samples a capture found: by name, in any marker order, with
// markers the capture lacks counted as not found, at the asked fraction seen by both cameras.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "huecap/error.hpp"
#include "huecap/synth/visibility.hpp"

namespace {

using namespace huecap;

render::MarkerVisibility seen(double fraction) {
    render::MarkerVisibility v;
    v.total_pixels = 1;
    v.visible_pixels = fraction;
    return v;
}

TEST(TakeVisibility, CountsVisibleSamplesCapturedUnderTheirOwnName) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0, 1);
        const int frames = 30, markers = 5;
        MarkerSequence truth;
        truth.names = {"a", "b", "c", "d", "e"};
        truth.resize(frames);
        // The capture names the markers in another order and lacks "e".
        MarkerSequence captured;
        captured.names = {"d", "c", "b", "a"};
        captured.resize(frames);
        synth::TakeVisibility visibility;
        long visible = 0, found = 0, visible_loose = 0;
        for (int f = 0; f < frames; ++f) {
            std::vector<render::MarkerVisibility> l, r;
            for (int m = 0; m < markers; ++m) {
                const double fl = u(rng) < 0.3 ? u(rng) : 1.0, fr = u(rng) < 0.3 ? u(rng) : 1.0;
                l.push_back(seen(fl));
                r.push_back(seen(fr));
                const int c = captured.find(truth.names[static_cast<std::size_t>(m)]);
                const bool got = c >= 0 && u(rng) < 0.8;
                if (got) captured.at(f, c) = Eigen::Vector3f(0.1f * m, 1, 2);
                if (fl >= 0.95 && fr >= 0.95) {
                    ++visible;
                    found += got;
                }
                visible_loose += fl >= 0.5 && fr >= 0.5;
            }
            visibility.add_frame(l, r);
        }
        ASSERT_EQ(visibility.frame_count(), frames);
        const synth::VisibleCount v = synth::count_visible(captured, truth, visibility, 0.95);
        EXPECT_EQ(v.visible, visible) << "seed " << seed;
        EXPECT_EQ(v.found, found) << "seed " << seed;
        EXPECT_LT(v.found, v.visible);  // "e" is never found
        EXPECT_EQ(synth::count_visible(captured, truth, visibility, 0.5).visible, visible_loose);
        EXPECT_DOUBLE_EQ(visibility.share_seen_by_both(0.5), double(visible_loose) / (frames * markers));
    }
}

TEST(TakeVisibility, RefusesFramesOfAnotherMarkerCount) {
    synth::TakeVisibility v;
    v.add_frame({seen(1), seen(1)}, {seen(1), seen(0.5)});
    EXPECT_THROW(v.add_frame({seen(1)}, {seen(1)}), Error);
    EXPECT_THROW(v.add_frame({seen(1), seen(1)}, {seen(1)}), Error);
    MarkerSequence truth;
    truth.names = {"a", "b", "c"};
    truth.resize(1);
    EXPECT_THROW(synth::count_visible(truth, truth, v, 0.9), Error);
}

}  // namespace

// A ball partly out of the frame is not wholly seen: the share of its disc inside the image,
// on a family of positions across each border, against the disc's geometry.
TEST(BallShareInImage, CountsThePartOutsideTheFrameAsNotSeen) {
    render::Camera camera;  // 640 x 480, fx 500, looking down +z
    const double radius = 0.045, z = 6.0, r_px = camera.fx * radius / z;
    EXPECT_DOUBLE_EQ(synth::ball_share_in_image(camera, {0, 0, z}, radius), 1.0);
    EXPECT_EQ(synth::ball_share_in_image(camera, {0, 0, -z}, radius), 0.0);  // behind the camera
    for (double offset_of_radius : {-1.5, -0.8, -0.4, 0.0, 0.3, 0.7, 1.2}) {
        // The disc's centre offset_of_radius radii beyond the right border (x = width - 0.5).
        const double u = camera.width - 0.5 + offset_of_radius * r_px;
        const double x = (u - camera.cx) * z / camera.fx;
        const double share = synth::ball_share_in_image(camera, {x, 0, z}, radius);
        // The share of a unit disc beyond the line x = d from its centre, a circular segment,
        // is what stays inside when the centre lies d radii beyond the border.
        const double d = std::clamp(offset_of_radius, -1.0, 1.0);
        const double inside = (std::acos(d) - d * std::sqrt(1 - d * d)) / M_PI;
        EXPECT_NEAR(share, inside, 0.01) << "offset " << offset_of_radius;
        // And over the top border, the same.
        const double v = -0.5 - offset_of_radius * r_px;
        EXPECT_NEAR(synth::ball_share_in_image(camera, {0, (v - camera.cy) * z / camera.fy, z}, radius), inside, 0.01);
    }
    render::MarkerVisibility half{40.0, 40.0};  // every pixel the image holds shows
    synth::count_outside_image_as_hidden(half, 0.5);
    EXPECT_DOUBLE_EQ(half.fraction(), 0.5);
    render::MarkerVisibility whole{30.0, 40.0};
    synth::count_outside_image_as_hidden(whole, 1.0);
    EXPECT_DOUBLE_EQ(whole.fraction(), 0.75);
    render::MarkerVisibility gone{0.0, 0.0};
    synth::count_outside_image_as_hidden(gone, 0.0);
    EXPECT_EQ(gone.fraction(), 0.0);
}
