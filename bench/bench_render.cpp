// Render throughput: frames per second at 640x480 and 1280x720 for the viewer scene (body,
// markers, grid, 4x MSAA), with and without PNG encoding, and synthetic stereo pairs per second
// (both views, marker visibility, no video encoding). Prints wall-clock and CPU figures: on a
// shared machine the CPU figure is the steadier one.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "huecap/io/builtin_motions.hpp"
#include "huecap/synth/synth.hpp"
#include "huecap/render/take_render.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
    double wall_fps, cpu_fps;
};

template <class F>
Timing measure(int n, F&& body) {
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < n; ++i) body(i);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    return {n / wall, n / cpu};
}

}  // namespace

int main(int argc, char** argv) {
    using namespace huecap;
    const int frames = argc > 1 ? std::atoi(argv[1]) : 30;
    const Clip walk = builtin_walk();
    std::printf("huecap render benchmark: %d frames each (built-in walk)\n", frames);
    std::printf("%-40s %12s %12s\n", "", "wall fps", "cpu fps");
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
        render::TakeRenderOptions o;
        o.width = w;
        o.height = h;
        o.trail_joints = {"l_ankle", "r_ankle"};
        render::TakeRenderer take(walk, o);
        take.render(0);  // warm up (context, shaders)
        const Timing plain = measure(frames, [&](int i) { take.render(i % take.frame_count()); });
        std::vector<unsigned char> png;
        const Timing encoded = measure(frames, [&](int i) {
            const cv::Mat image = take.render(i % take.frame_count());
            cv::imencode(".png", image, png);
        });
        std::printf("%-40s %12.1f %12.1f\n", (std::to_string(w) + "x" + std::to_string(h) + " render").c_str(),
                    plain.wall_fps, plain.cpu_fps);
        std::printf("%-40s %12.1f %12.1f\n", (std::to_string(w) + "x" + std::to_string(h) + " render + PNG").c_str(),
                    encoded.wall_fps, encoded.cpu_fps);
    }
    synth::SynthOptions options;
    const synth::SynthPlan plan = synth::plan_synth(walk, options);
    synth::SynthRenderer synth(plan, options);
    std::vector<render::MarkerVisibility> lv, rv;
    synth.render(0, &lv, &rv);
    const Timing pairs = measure(frames, [&](int i) { synth.render(i % synth.frame_count(), &lv, &rv); });
    std::printf("%-40s %12.1f %12.1f\n", "synth stereo pairs 640x480 (+visibility)", pairs.wall_fps, pairs.cpu_fps);
    return 0;
}
