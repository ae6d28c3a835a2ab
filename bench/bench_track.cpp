// Tracking throughput: frames per second of the tracker alone and of the capture layer fed
// blobs (link table, triangulation, size test, tracking) on a synthetic walk of 16 markers
// seen through the paper's rig, with one false point a frame. Prints figures; not a test.
#include <chrono>
#include <cstdio>
#include <random>

#include "../tests/track/synthetic_walk.hpp"
#include "huecap/capture/stereo_capture.hpp"
#include "huecap/track/marker_tracker.hpp"

using namespace huecap;

namespace {

template <class F>
double per_second(int frames, F&& run) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return frames / s;
}

}  // namespace

int main() {
    const int frames = 3000;
    test::WalkSettings walk;
    walk.heading_rad = M_PI / 2;
    walk.start = {-1.5, 0, -6.0};
    walk.speed_m_s = 0.0;  // walk on the spot so every frame stays in view
    const auto truth = test::synthetic_walk(frames, walk);
    StereoRig rig = StereoRig::paper();
    rig.pose = RigPose::looking_at({0, 1.0, 0}, {0, 0.9, -6});
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);

    std::vector<std::vector<FramePoint>> points(static_cast<std::size_t>(frames));
    std::vector<std::vector<Blob>> left(static_cast<std::size_t>(frames)), right(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        for (std::size_t m = 0; m < truth[static_cast<std::size_t>(f)].size(); ++m) {
            const Eigen::Vector3d w = truth[static_cast<std::size_t>(f)][m];
            const int colour = test::walk_markers()[m].colour;
            points[static_cast<std::size_t>(f)].push_back({w, colour, 0.14, 1.0});
            const StereoProjection p = project(rig, w);
            Blob b;
            b.colour_class = colour;
            b.area = 300;
            b.confidence = 1;
            b.centre = p.left + Eigen::Vector2d(noise(rng), noise(rng));
            left[static_cast<std::size_t>(f)].push_back(b);
            b.centre = p.right + Eigen::Vector2d(noise(rng), noise(rng));
            right[static_cast<std::size_t>(f)].push_back(b);
        }
        points[static_cast<std::size_t>(f)].push_back({truth[static_cast<std::size_t>(f)][0] + Eigen::Vector3d(0.7, 0.3, 0), 3, 0.14, 0.5});
    }

    MarkerTracker tracker(test::walk_tracker_model());
    long labelled = 0;
    const double track_fps = per_second(frames, [&] {
        for (const auto& p : points) {
            const TrackedFrame f = tracker.track(p);
            for (int q : f.point_of_marker) labelled += q >= 0;
        }
    });
    StereoCapture capture(rig, test::walk_tracker_model(), nullptr);  // fed blobs: no class table
    const double session_fps = per_second(frames, [&] {
        for (int f = 0; f < frames; ++f) capture.add_blobs(left[static_cast<std::size_t>(f)], right[static_cast<std::size_t>(f)]);
    });
    std::vector<FramePoint> one = points[0];
    const double start_fps = per_second(200, [&] {
        for (int k = 0; k < 200; ++k) align_template(test::walk_tracker_model(), one);
    });
    std::printf("tracker, 16 markers + 1 false point: %.0f frames/s (%.1f markers labelled per frame)\n", track_fps,
                double(labelled) / frames);
    std::printf("blobs -> link table -> triangulation -> tracking: %.0f stereo frames/s (%.1f markers per frame)\n",
                session_fps, capture.stats().markers_per_frame());
    std::printf("start-up alignment (24 yaws x 8 rounds): %.0f per second\n", start_fps);
    return 0;
}
