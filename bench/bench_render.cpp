// Render throughput: frames per second at 640x480 and 1280x720 for the viewer scene (body,
// markers, trails, grid, overlay) as `huecap render` draws it (the layered pass: backdrop kept
// while the camera stands still, shapes at 2 x 2 in their rectangle), with a camera following
// the root (backdrop redrawn every frame), with PNG encoding, and the whole-frame 4x MSAA pass
// for comparison; then synthetic stereo pairs per second (both views, marker visibility, no
// video encoding). Prints wall-clock and CPU figures: on a shared machine the CPU figure (all
// of the process's threads, llvmpipe's included) is the steadier one.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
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
    auto row = [](const std::string& what, const Timing& t) {
        std::printf("%-40s %12.1f %12.1f\n", what.c_str(), t.wall_fps, t.cpu_fps);
    };
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
        const std::string size = std::to_string(w) + "x" + std::to_string(h);
        auto renderer = [&](bool follow, bool layered) {
            render::TakeRenderOptions o;
            o.width = w;
            o.height = h;
            o.trail_joints = {"l_ankle", "r_ankle"};
            o.follow_root = follow;
            o.quality.layered = layered;
            auto take = std::make_unique<render::TakeRenderer>(walk, o);
            take->render(0);  // warm up (context, shaders)
            return take;
        };
        auto take = renderer(false, true);
        row(size + " render", measure(frames, [&](int i) { take->render(i % take->frame_count()); }));
        std::vector<unsigned char> png;
        row(size + " render + PNG", measure(frames, [&](int i) {
                const cv::Mat image = take->render(i % take->frame_count());
                cv::imencode(".png", image, png);
            }));
        take = renderer(true, true);
        row(size + " render, camera following", measure(frames, [&](int i) { take->render(i % take->frame_count()); }));
        take = renderer(false, false);
        row(size + " render, whole-frame 4x MSAA", measure(frames, [&](int i) { take->render(i % take->frame_count()); }));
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
