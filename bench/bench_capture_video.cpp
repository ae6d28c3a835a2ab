// Capture from video against the decode bound: `huecap capture` on a stereo pair of H.264 MP4
// files (whole process: start, colour table, decoding, detection, tracking, writing) next to
// `ffmpeg` decoding the same two files to nothing, and their ratio, at 640x480 and 1280x720.
// The takes are filmed by `huecap synth` (the built-in walk, looped to 270 frames). Each figure
// is the best of three runs, wall clock and processor time (user + system, children included):
// on a shared machine the best run is the one least disturbed.
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Cost {
    double wall = 1e30, cpu = 1e30;
};

double children_cpu() {
    rusage u{};
    ::getrusage(RUSAGE_CHILDREN, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

void run_or_die(const std::string& cmd) {
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "bench_capture_video: failed: %s\n", cmd.c_str());
        std::exit(1);
    }
}

Cost best_of(int runs, const std::string& cmd) {
    Cost best;
    for (int r = 0; r < runs; ++r) {
        const double cpu0 = children_cpu();
        const auto t0 = std::chrono::steady_clock::now();
        run_or_die(cmd);
        best.wall = std::min(best.wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        best.cpu = std::min(best.cpu, children_cpu() - cpu0);
    }
    return best;
}

// A 270-frame stereo take at width x height: the 3 s built-in walk filmed and looped 3 times.
fs::path make_take(const fs::path& dir, int width, int height) {
    const fs::path take = dir / (std::to_string(width) + "x" + std::to_string(height));
    fs::create_directories(take);
    std::string rig;
    if (width != 640 || height != 480) {
        // The paper's rig with a 16:9 sensor of the same pixel size, placed as synth places its own.
        const double pixel_mm = 4.8 / 640;
        char size[128];
        std::snprintf(size, sizeof size, "--sensor %.4fx%.4fmm --size %dx%d", pixel_mm * width, pixel_mm * height, width, height);
        run_or_die(std::string(HUECAP_EXE) + " rig new --baseline 240mm --focal 8mm " + size + " --height 1.1 -o " +
                   q(take / "film_rig.json") + " > /dev/null");
        rig = " --rig " + q(take / "film_rig.json");
    }
    run_or_die(std::string(HUECAP_EXE) + " synth builtin:walk" + rig + " -o " + q(take / "once") + " > /dev/null 2>&1");
    for (const char* side : {"left", "right"})
        run_or_die("ffmpeg -nostdin -loglevel error -y -stream_loop 2 -i " + q(take / "once" / (std::string(side) + ".mp4")) +
                   " -c copy " + q(take / (std::string(side) + ".mp4")));
    fs::copy_file(take / "once/rig.json", take / "rig.json", fs::copy_options::overwrite_existing);
    return take;
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
    const fs::path dir = fs::temp_directory_path() / ("huecap_bench_capture_" + std::to_string(::getpid()));
    std::printf("huecap capture from MP4 vs ffmpeg decoding the same two files (270 stereo frames, best of %d)\n", runs);
    std::printf("%-10s %16s %16s %8s %16s %16s %8s\n", "size", "ffmpeg wall s", "capture wall s", "ratio", "ffmpeg cpu s",
                "capture cpu s", "ratio");
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
        const fs::path take = make_take(dir, w, h);
        const std::string l = q(take / "left.mp4"), r = q(take / "right.mp4");
        const Cost decode = best_of(runs, "ffmpeg -nostdin -loglevel error -i " + l + " -i " + r + " -map 0:v -map 1:v -f null -");
        const Cost capture = best_of(runs, std::string(HUECAP_EXE) + " capture --left " + l + " --right " + r + " --rig " +
                                               q(take / "rig.json") + " -o " + q(take / "markers.trc") + " -q > /dev/null");
        std::printf("%-10s %16.3f %16.3f %8.2f %16.3f %16.3f %8.2f\n", (std::to_string(w) + "x" + std::to_string(h)).c_str(),
                    decode.wall, capture.wall, capture.wall / decode.wall, decode.cpu, capture.cpu, capture.cpu / decode.cpu);
        std::fflush(stdout);
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 0;
}
