// Capture from video against the decode bound: `huecap capture` on a stereo pair of H.264 MP4
// files (whole process: start, colour table, decoding, detection, tracking, writing) next to
// `ffmpeg` decoding the same two files to nothing, and their ratio, at 640x480 and 1280x720.
// The takes are filmed by `huecap synth` (the built-in walk, looped to 270 frames). Each figure
// is the best of three runs, wall clock and processor time (user + system, children included):
// on a shared machine the best run is the one least disturbed, and the load average (from
// /proc/loadavg, which counts the bench's own runs too) before and after each size says how
// shared it was. Capture's peak memory is printed for the take and for one twice as long (it
// must not grow with the take).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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
    long peak_kb = 0;  // the largest resident set of any run
};

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The 1-minute load average, or -1 where /proc/loadavg cannot be read.
double load_average() {
    double load = -1.0;
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
        std::fclose(f);
    }
    return load;
}

// Runs `cmd` through the shell (which execs it); its wall time, processor time and peak memory.
Cost run_or_die(const std::string& cmd) {
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t child = ::fork();
    if (child == 0) {
        ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = -1;
    rusage u{};
    if (child < 0 || ::wait4(child, &status, 0, &u) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "bench_capture_video: failed: %s\n", cmd.c_str());
        std::exit(1);
    }
    Cost c;
    c.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.cpu = u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    c.peak_kb = u.ru_maxrss;
    return c;
}

Cost best_of(int runs, const std::string& cmd) {
    Cost best;
    for (int r = 0; r < runs; ++r) {
        const Cost c = run_or_die(cmd);
        best.wall = std::min(best.wall, c.wall);
        best.cpu = std::min(best.cpu, c.cpu);
        best.peak_kb = std::max(best.peak_kb, c.peak_kb);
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
    for (const char* side : {"left", "right"}) {
        run_or_die("ffmpeg -nostdin -loglevel error -y -stream_loop 2 -i " + q(take / "once" / (std::string(side) + ".mp4")) +
                   " -c copy " + q(take / (std::string(side) + ".mp4")));
        run_or_die("ffmpeg -nostdin -loglevel error -y -stream_loop 5 -i " + q(take / "once" / (std::string(side) + ".mp4")) +
                   " -c copy " + q(take / (std::string(side) + "_long.mp4")));
    }
    fs::copy_file(take / "once/rig.json", take / "rig.json", fs::copy_options::overwrite_existing);
    return take;
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
    const fs::path dir = fs::temp_directory_path() / ("huecap_bench_capture_" + std::to_string(::getpid()));
    std::printf("huecap capture from MP4 vs ffmpeg decoding the same two files (270 stereo frames, best of %d)\n", runs);
    std::printf("%-10s %14s %15s %6s %13s %14s %6s %12s %12s %11s\n", "size", "ffmpeg wall s", "capture wall s", "ratio",
                "ffmpeg cpu s", "capture cpu s", "ratio", "peak MB", "540 fr: MB", "load");
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
        const fs::path take = make_take(dir, w, h);
        const std::string l = q(take / "left.mp4"), r = q(take / "right.mp4");
        const double load_before = load_average();
        const Cost decode = best_of(runs, "ffmpeg -nostdin -loglevel error -i " + l + " -i " + r + " -map 0:v -map 1:v -f null -");
        const auto capture_command = [&](const std::string& left, const std::string& right) {
            return std::string(HUECAP_EXE) + " capture --left " + left + " --right " + right + " --rig " +
                   q(take / "rig.json") + " -o " + q(take / "markers.trc") + " -q > /dev/null";
        };
        const Cost capture = best_of(runs, capture_command(l, r));
        const Cost longer = run_or_die(capture_command(q(take / "left_long.mp4"), q(take / "right_long.mp4")));
        char load[32];
        std::snprintf(load, sizeof load, "%.1f-%.1f", load_before, load_average());
        std::printf("%-10s %14.3f %15.3f %6.2f %13.3f %14.3f %6.2f %12.1f %12.1f %11s\n",
                    (std::to_string(w) + "x" + std::to_string(h)).c_str(), decode.wall, capture.wall,
                    capture.wall / decode.wall, decode.cpu, capture.cpu, capture.cpu / decode.cpu, capture.peak_kb / 1024.0,
                    longer.peak_kb / 1024.0, load);
        std::fflush(stdout);
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 0;
}
