// C3D read throughput on the shared recordings: frames/s, MB/s and marker samples/s, parsing
// from memory (read_c3d_bytes) and from a local copy on disk (read_c3d); and write_c3d
// throughput (through AtomicFile to the temporary folder) on each.
//
//   huecap_bench_c3d [path/to/shared/data] [--seconds S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "huecap/atomic_file.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/c3d.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs `work` for at least `seconds` (and at least 3 times) after one warm-up; runs per second.
template <typename Work>
double runs_per_second(double seconds, Work work) {
    work();
    int runs = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    while (runs < 3 || elapsed < seconds) {
        work();
        ++runs;
        elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    }
    return runs / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
    fs::path data = fs::path(HUECAP_SOURCE_DIR) / ".." / "shared" / "data";
    if (const char* env = std::getenv("HUECAP_DATA"); env && *env) data = env;
    double seconds = 0.5;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) seconds = std::atof(argv[++i]);
        else data = argv[i];
    }
    const fs::path dir = data / "c3d";
    if (!fs::is_directory(dir)) {
        std::fprintf(stderr, "huecap_bench_c3d: no C3D folder at %s (pass the shared data folder)\n", dir.c_str());
        return 1;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().extension() == ".c3d") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    const fs::path out = fs::temp_directory_path() / "huecap_bench_c3d.c3d";

    std::printf("%-36s %7s %6s %9s  %12s %8s %13s  %12s  %12s\n", "file", "frames", "points", "bytes",
                "read frames/s", "MB/s", "samples/s", "disk frames/s", "write frames/s");
    double total_frames = 0, total_bytes = 0, total_time = 0;
    for (const fs::path& path : files) {
        const std::string bytes = huecap::read_file(path);
        const std::string name = fs::relative(path, dir).string();
        const huecap::MarkerSequence m = huecap::read_c3d_bytes(bytes, name);
        const double frames = m.frame_count();
        const double per_s = runs_per_second(seconds, [&] { (void)huecap::read_c3d_bytes(bytes, name); });
        // From a local copy: the shared data folder's own I/O speed is not huecap's.
        const fs::path local = fs::temp_directory_path() / "huecap_bench_c3d_input.c3d";
        huecap::write_file_atomically(local, bytes);
        const double disk_per_s = runs_per_second(seconds, [&] { (void)huecap::read_c3d(local); });
        fs::remove(local);
        const double write_per_s = runs_per_second(seconds, [&] { huecap::write_c3d(m, out); });
        std::printf("%-36s %7.0f %6d %9zu  %12.0f %8.1f %13.3g  %12.0f  %12.0f\n", name.c_str(), frames,
                    m.marker_count(), bytes.size(), frames * per_s, bytes.size() * per_s / 1e6,
                    frames * m.marker_count() * per_s, frames * disk_per_s, frames * write_per_s);
        total_frames += frames;
        total_bytes += static_cast<double>(bytes.size());
        total_time += 1.0 / per_s;
    }
    std::error_code ec;
    fs::remove(out, ec);
    std::printf("all files, from memory: %.0f frames/s, %.1f MB/s\n", total_frames / total_time,
                total_bytes / total_time / 1e6);
    return 0;
}
