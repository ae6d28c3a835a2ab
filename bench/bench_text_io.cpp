// Text I/O throughput: BVH read and write (the CMU 131_01 walk: 31 joints, 994 frames), TRC read
// and write (OpenSim's 49-marker static trial), marker CSV read and write. Parsing is timed from
// text in memory; writing to text in memory, and once more through the file system.
// Usage: huecap_bench_text_io [DATA_DIR]   (default ../shared/data next to the source tree)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "huecap/atomic_file.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/trc.hpp"

namespace fs = std::filesystem;

namespace {

// Best of `rounds` timings of `work`, each repeated until it takes at least 0.2 s; seconds per run.
double seconds_per_run(const std::function<void()>& work, int rounds = 3) {
    double best = 1e30;
    for (int r = 0; r < rounds; ++r) {
        int runs = 0;
        const auto start = std::chrono::steady_clock::now();
        double elapsed = 0;
        do {
            work();
            ++runs;
            elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        } while (elapsed < 0.2);
        best = std::min(best, elapsed / runs);
    }
    return best;
}

void report(const char* what, double bytes, double seconds, const char* extra = "") {
    std::printf("%-34s %8.1f MB/s  (%.2f ms per run, %.0f KB)%s\n", what, bytes / seconds / 1e6, seconds * 1e3,
                bytes / 1e3, extra);
}

}  // namespace

int main(int argc, char** argv) {
    const fs::path data = argc > 1 ? fs::path(argv[1]) : fs::path(HUECAP_SOURCE_DIR) / ".." / "shared" / "data";
    const fs::path bvh_path = data / "bvh" / "cmu_131_01.bvh";
    const fs::path trc_path = data / "trc" / "subject01_static.trc";
    if (!fs::exists(bvh_path) || !fs::exists(trc_path)) {
        std::fprintf(stderr, "bench_text_io: shared data not found under %s\n", data.string().c_str());
        return 1;
    }
    const fs::path scratch = fs::temp_directory_path() / "huecap_bench_text_io";
    fs::create_directories(scratch);

    const std::string bvh_text = huecap::read_file(bvh_path);
    huecap::Clip clip;
    report("BVH read (CMU 131_01, parse)", bvh_text.size(),
           seconds_per_run([&] { clip = huecap::parse_bvh(bvh_text, "cmu.bvh"); }));
    std::string written;
    const double bvh_write = seconds_per_run([&] { written = huecap::bvh_to_string(clip); });
    report("BVH write (to text)", written.size(), bvh_write);
    report("BVH write (to file, atomic)", written.size(),
           seconds_per_run([&] { huecap::write_bvh(clip, scratch / "cmu.bvh"); }));
    std::printf("%-34s %8.0f frames/s read, %.0f frames/s written\n", "BVH frames (31 joints)",
                clip.frame_count() / seconds_per_run([&] { clip = huecap::parse_bvh(bvh_text, "cmu.bvh"); }),
                clip.frame_count() / bvh_write);

    const std::string trc_text = huecap::read_file(trc_path);
    huecap::MarkerSequence markers;
    report("TRC read (OpenSim static, parse)", trc_text.size(),
           seconds_per_run([&] { markers = huecap::parse_trc(trc_text, "static.trc"); }));
    huecap::write_trc(markers, scratch / "static.trc");
    report("TRC write (to file, atomic)", fs::file_size(scratch / "static.trc"),
           seconds_per_run([&] { huecap::write_trc(markers, scratch / "static.trc"); }));

    huecap::write_markers_csv(markers, scratch / "static.csv");
    const std::string csv_text = huecap::read_file(scratch / "static.csv");
    report("CSV markers read (parse)", csv_text.size(),
           seconds_per_run([&] { markers = huecap::parse_markers_csv(csv_text, "static.csv"); }));
    report("CSV markers write (to file, atomic)", csv_text.size(),
           seconds_per_run([&] { huecap::write_markers_csv(markers, scratch / "static.csv"); }));
    fs::remove_all(scratch);
    return 0;
}
