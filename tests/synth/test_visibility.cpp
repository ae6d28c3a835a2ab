// The one count of visible truth samples a capture found: by name, in any marker order, with
// markers the capture lacks counted as not found, at the asked fraction seen by both cameras.
#include <gtest/gtest.h>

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
