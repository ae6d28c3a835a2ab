// Front-end throughput: colour classification, marker detection, link plus triangulation and
// whole stereo frames, at 640x480 and 1920x1080, one thread and all threads, side by side with a
// plain OpenCV pipeline (BGR -> HSV, inRange per colour, connectedComponentsWithStats) run on the
// same synthetic stereo frames. Accuracy (recall, false markers, centre error against the exact
// ground truth) is printed for every detector, so speed is compared at known recall.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <thread>
#include <vector>

#include <time.h>

#include "huecap/capture/stereo_capture.hpp"
#include "huecap/detect/class_runs.hpp"
#include "huecap/detect/marker_detector.hpp"
#include "huecap/detect/synthetic_markers.hpp"
#include "huecap/stereo/link.hpp"
#include "huecap/stereo/rig.hpp"

using namespace huecap;
using Clock = std::chrono::steady_clock;

namespace {

struct StereoFrame {
    cv::Mat left, right;
    std::vector<SyntheticMarkerTruth> truth_left, truth_right;
};

// Markers of the six classes on a loose 3-D grid 3.5-5 m in front of the rig, distractors among
// them, a grey torso and skin-coloured limbs behind: both views drawn with exact coverage.
StereoFrame make_frame(const StereoRig& rig, const MarkerColourSet& colours, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double f = rig.focal_px(), b = rig.baseline_m() * 1000.0;
    const int W = rig.width(), H = rig.height();
    SyntheticImageSpec left;
    left.width = W;
    left.height = H;
    left.focal_px = f;
    left.principal_px = {(W - 1) / 2.0, (H - 1) / 2.0};
    left.seed = seed * 2 + 1;
    const auto distractors = distractor_colours();
    const int cols = 6, rows = 4;
    const double z_mid = 4200.0;
    const double half_w = 0.45 * W * z_mid / f, half_h = 0.42 * H * z_mid / f;
    int n = 0;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c, ++n) {
            SyntheticSphere s;
            const double z = 3500.0 + 1500.0 * unit(rng);
            const double x = -half_w + 2 * half_w * (c + 0.2 + 0.6 * unit(rng)) / cols;
            const double y = -half_h + 2 * half_h * (r + 0.2 + 0.6 * unit(rng)) / rows;
            // Rescale so the image position stays in its cell at any depth.
            s.centre_mm = {x * z / z_mid, y * z / z_mid, z};
            s.radius_mm = 25.0 + 10.0 * unit(rng);
            if (n < 18) {
                s.colour_class = n % static_cast<int>(colours.classes.size());
                s.srgb = colours.classes[s.colour_class].display_srgb;
            } else {
                s.srgb = distractors[n % distractors.size()];
            }
            left.spheres.push_back(s);
        }
    left.bodies.push_back({{0.5 * W, 0.55 * H}, {0.12 * W, 0.3 * H}, 0.1, {150, 150, 150}});
    left.bodies.push_back({{0.32 * W, 0.5 * H}, {0.04 * W, 0.22 * H}, 0.4, {224, 172, 145}});
    left.bodies.push_back({{0.7 * W, 0.5 * H}, {0.04 * W, 0.22 * H}, -0.4, {198, 134, 66}});
    // The right camera sits b to the right: points move left by f b / z (eq. 6).
    SyntheticImageSpec right = left;
    right.seed = seed * 2 + 2;
    for (auto& s : left.spheres) s.centre_mm.x() += b / 2;
    for (auto& s : right.spheres) s.centre_mm.x() -= b / 2;
    for (auto& body : right.bodies) body.centre_px.x() -= f * b / 4500.0;
    StereoFrame frame;
    frame.left = render_synthetic_markers(left, &frame.truth_left);
    frame.right = render_synthetic_markers(right, &frame.truth_right);
    return frame;
}

// The plain OpenCV pipeline: HSV thresholds around each class's display hue.
class OpenCvBaseline {
public:
    explicit OpenCvBaseline(const MarkerColourSet& colours) {
        for (const auto& c : colours.classes) {
            cv::Mat px(1, 1, CV_8UC3, cv::Scalar(c.display_srgb[2], c.display_srgb[1], c.display_srgb[0])), hsv;
            cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
            hues_.push_back(hsv.at<cv::Vec3b>(0, 0)[0]);
        }
    }
    void detect(const cv::Mat& bgr, std::vector<Blob>& blobs) {
        blobs.clear();
        cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
        for (size_t k = 0; k < hues_.size(); ++k) {
            const int lo = hues_[k] - kHueHalfWidth, hi = hues_[k] + kHueHalfWidth;
            cv::inRange(hsv_, cv::Scalar(std::max(lo, 0), kMinS, kMinV), cv::Scalar(std::min(hi, 179), 255, 255), mask_);
            if (lo < 0 || hi > 179) {  // red wraps around hue 0
                cv::inRange(hsv_, cv::Scalar(lo < 0 ? 180 + lo : 0, kMinS, kMinV),
                            cv::Scalar(lo < 0 ? 179 : hi - 180, 255, 255), wrap_);
                cv::bitwise_or(mask_, wrap_, mask_);
            }
            const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
            for (int i = 1; i < n; ++i) {
                if (stats_.at<int>(i, cv::CC_STAT_AREA) < 4) continue;
                Blob b;
                b.centre = {centroids_.at<double>(i, 0), centroids_.at<double>(i, 1)};
                b.colour_class = static_cast<int>(k);
                b.area = stats_.at<int>(i, cv::CC_STAT_AREA);
                b.confidence = 1.0;
                blobs.push_back(b);
            }
        }
    }

private:
    static constexpr int kHueHalfWidth = 6, kMinS = 120, kMinV = 40;
    std::vector<int> hues_;
    cv::Mat hsv_, mask_, wrap_, labels_, stats_, centroids_;
};

struct Accuracy {
    long truth = 0, found = 0, false_markers = 0, measured = 0;
    double sum_error = 0, max_error = 0;
};

void score(const std::vector<Blob>& blobs, const std::vector<SyntheticMarkerTruth>& truth, double radius_factor,
           Accuracy& a) {
    std::vector<int> hit(truth.size(), -1);
    for (size_t i = 0; i < blobs.size(); ++i) {
        int best = -1;
        double best_d = 1e300;
        for (size_t t = 0; t < truth.size(); ++t) {
            if (truth[t].colour_class != blobs[i].colour_class || hit[t] >= 0) continue;
            const Eigen::Vector2d& at = truth[t].clipped ? truth[t].coverage_centroid_px : truth[t].centre_px;
            const double d = (blobs[i].centre - at).norm();
            if (d <= std::max(1.5, radius_factor * truth[t].radius_px) && d < best_d) {
                best_d = d;
                best = static_cast<int>(t);
            }
        }
        if (best < 0) {
            ++a.false_markers;
            continue;
        }
        hit[best] = static_cast<int>(i);
        if (!truth[best].clipped) {
            ++a.measured;
            a.sum_error += best_d;
            a.max_error = std::max(a.max_error, best_d);
        }
    }
    for (size_t t = 0; t < truth.size(); ++t)
        if (truth[t].colour_class >= 0) {
            ++a.truth;
            a.found += hit[t] >= 0;
        }
}

// The machine is shared: besides wall-clock rates, every figure is also given per second of this
// process's own CPU time (the rate an unloaded core would reach).
double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Rate {
    double wall = 0, cpu = 0;  // calls per wall second, calls per CPU second (per thread)
};

// Calls run(i) for i = 0, 1, 2, ... for at least `seconds` of CPU time, best of three tries.
Rate rate(const std::function<void(long)>& run, double seconds = 0.3) {
    Rate best;
    long i = 0;
    for (int attempt = 0; attempt < 3; ++attempt) {
        const auto start = Clock::now();
        const double cpu_start = thread_cpu_seconds();
        long calls = 0;
        double cpu = 0;
        do {
            run(i++);
            ++calls;
            cpu = thread_cpu_seconds() - cpu_start;
        } while (cpu < seconds);
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        best.wall = std::max(best.wall, calls / wall);
        best.cpu = std::max(best.cpu, calls / cpu);
    }
    return best;
}

// `threads` workers, each with its own state from make_worker(), sharing one counter: total
// calls per wall second, and `threads` times the calls per CPU second of the workers together.
Rate rate_threads(unsigned threads, const std::function<std::function<void(long)>()>& make_worker, double seconds = 0.6) {
    Rate best;
    for (int attempt = 0; attempt < 3; ++attempt) {
        std::vector<std::function<void(long)>> workers;
        for (unsigned t = 0; t < threads; ++t) workers.push_back(make_worker());
        std::atomic<long> next{0};
        std::atomic<bool> stop{false};
        std::vector<double> cpu(threads, 0.0);
        std::vector<std::thread> pool;
        const auto start = Clock::now();
        for (unsigned t = 0; t < threads; ++t)
            pool.emplace_back([&, t] {
                const double c0 = thread_cpu_seconds();
                while (!stop.load(std::memory_order_relaxed)) workers[t](next.fetch_add(1));
                cpu[t] = thread_cpu_seconds() - c0;
            });
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
        stop = true;
        for (auto& th : pool) th.join();
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        double cpu_total = 0;
        for (double c : cpu) cpu_total += c;
        best.wall = std::max(best.wall, next.load() / elapsed);
        best.cpu = std::max(best.cpu, next.load() / cpu_total * threads);
    }
    return best;
}

void print_accuracy(const char* name, const Accuracy& a) {
    std::printf("    %-22s recall %6.2f%% (%ld/%ld)  false %3ld  centre error mean %.3f max %.3f px\n", name,
                100.0 * a.found / std::max(1L, a.truth), a.found, a.truth, a.false_markers,
                a.sum_error / std::max(1L, a.measured), a.max_error);
}

void run_resolution(const char* label, const StereoRig& rig, const MarkerColourSet& colours,
                    const std::shared_ptr<const MarkerClassLut>& lut) {
    constexpr int kFrames = 6;
    std::vector<StereoFrame> frames;
    for (int i = 0; i < kFrames; ++i) frames.push_back(make_frame(rig, colours, 1000 + i));
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    const double mpix = rig.width() * rig.height() / 1e6;
    std::printf("\n%s (%d x %d, %.2f Mpx), %d stereo frames, %u hardware threads\n", label, rig.width(), rig.height(),
                mpix, kFrames, threads);

    // Accuracy first, on every frame and both views.
    MarkerDetector detector(lut);
    DetectorOptions paper_options;
    paper_options.centres = CentreMethod::paper;
    // d_thr: above a marker diameter (about 0.02 f here), below the markers' spacing (cells of W / 6).
    paper_options.paper_distance_threshold_px = 0.05 * rig.width();
    MarkerDetector paper(lut, paper_options);
    OpenCvBaseline baseline(colours);
    Accuracy ours, theirs, paper_accuracy;
    std::vector<Blob> l, r;
    long linked = 0, pairs = 0;
    for (const auto& f : frames) {
        detector.detect(f.left, l);
        score(l, f.truth_left, 0.5, ours);
        detector.detect(f.right, r);
        score(r, f.truth_right, 0.5, ours);
        linked += static_cast<long>(link_blobs(rig, l, r).size());
        for (const auto& t : f.truth_left) pairs += t.colour_class >= 0;
        baseline.detect(f.left, l);
        score(l, f.truth_left, 0.5, theirs);
        baseline.detect(f.right, r);
        score(r, f.truth_right, 0.5, theirs);
        paper.detect(f.left, l);
        score(l, f.truth_left, 1.5, paper_accuracy);
        paper.detect(f.right, r);
        score(r, f.truth_right, 1.5, paper_accuracy);
    }
    std::printf("  accuracy against exact ground truth:\n");
    print_accuracy("huecap (components)", ours);
    print_accuracy("huecap (paper table)", paper_accuracy);
    print_accuracy("OpenCV HSV baseline", theirs);
    std::printf("    link table: %ld stereo points from %ld visible marker pairs\n", linked, pairs);

    cv::setNumThreads(1);  // every figure below is per worker thread; workers parallelise frames
    std::vector<ClassRun> runs;
    std::vector<int> first;
    cv::Mat classes;
    const Rate classify = rate([&](long i) {
        extract_class_runs(frames[i % kFrames].left, *lut, 0, rig.height(), runs, first);
    });
    const Rate classify_full = rate([&](long i) { classify_pixels(frames[i % kFrames].left, *lut, classes); });
    cv::Mat hsv;
    const Rate baseline_classify = rate([&](long i) { cv::cvtColor(frames[i % kFrames].left, hsv, cv::COLOR_BGR2HSV); });
    const Rate detect = rate([&](long i) { detector.detect(frames[i % kFrames].left, l); });
    const Rate detect_paper = rate([&](long i) { paper.detect(frames[i % kFrames].left, l); }, 0.2);
    const Rate detect_baseline = rate([&](long i) { baseline.detect(frames[i % kFrames].left, l); });
    std::vector<std::vector<Blob>> left_blobs(kFrames), right_blobs(kFrames);
    for (int i = 0; i < kFrames; ++i) {
        detector.detect(frames[i].left, left_blobs[i]);
        detector.detect(frames[i].right, right_blobs[i]);
    }
    const Rate link = rate([&](long i) { link_blobs(rig, left_blobs[i % kFrames], right_blobs[i % kFrames]); });

    auto ours_worker = [&] {
        auto d = std::make_shared<MarkerDetector>(lut);
        auto bl = std::make_shared<std::vector<Blob>>(), br = std::make_shared<std::vector<Blob>>();
        return std::function<void(long)>([&, d, bl, br](long i) {
            d->detect(frames[i % kFrames].left, *bl);
            d->detect(frames[i % kFrames].right, *br);
            link_blobs(rig, *bl, *br);
        });
    };
    auto baseline_worker = [&] {
        auto d = std::make_shared<OpenCvBaseline>(colours);
        auto bl = std::make_shared<std::vector<Blob>>(), br = std::make_shared<std::vector<Blob>>();
        return std::function<void(long)>([&, d, bl, br](long i) {
            d->detect(frames[i % kFrames].left, *bl);
            d->detect(frames[i % kFrames].right, *br);
            link_blobs(rig, *bl, *br);
        });
    };
    const Rate whole_1 = rate_threads(1, ours_worker), whole_n = rate_threads(threads, ours_worker);
    // The capture layer (what huecap capture runs per frame: detect both views, link,
    // triangulate, size test, track) on frame 1 held still, tracking the markers it links there.
    TrackerModel still_model;
    for (const StereoLink& l : link_blobs(rig, left_blobs[0], right_blobs[0]))
        still_model.markers.push_back({"m" + std::to_string(still_model.markers.size()), l.colour_class, l.point.world});
    StereoCapture layer(rig, still_model, lut);
    const Rate layer_1 = rate([&](long) { layer.add_frame(frames[0].left, frames[0].right); });
    const Rate base_1 = rate_threads(1, baseline_worker), base_n = rate_threads(threads, baseline_worker);

    std::printf("  per image, one thread (rate per CPU second; wall-clock on this shared machine in brackets):\n");
    const auto line = [&](const char* stage, const char* name, const Rate& r, const char* extra = "") {
        std::printf("    %-15s %-28s %8.0f /s %8.3f ms   [%6.0f /s]%s\n", stage, name, r.cpu, 1e3 / r.cpu, r.wall, extra);
    };
    char px_rate[64];
    std::snprintf(px_rate, sizeof px_rate, "  %.0f Mpx/s", classify.cpu * mpix);
    line("classification", "huecap runs (skip + table)", classify, px_rate);
    line("", "huecap table, every pixel", classify_full);
    line("", "OpenCV BGR->HSV only", baseline_classify);
    line("detection", "huecap components", detect);
    line("", "huecap paper marker table", detect_paper);
    char ratio[64];
    std::snprintf(ratio, sizeof ratio, "  (huecap %.1fx)", detect.cpu / detect_baseline.cpu);
    line("", "OpenCV baseline", detect_baseline, ratio);
    std::printf("  per stereo pair:\n");
    line("link+triangulate", "huecap link table", link);
    std::printf("    whole frame (detect left and right, link, triangulate), stereo pairs per second:\n");
    std::printf("      huecap           1 thread %7.0f [%6.0f]   %u threads %7.0f [%6.0f]\n", whole_1.cpu, whole_1.wall,
                threads, whole_n.cpu, whole_n.wall);
    std::printf("      capture layer    1 thread %7.0f [%6.0f]   (+ size test and tracking, frame 1 held still: %.1f of %zu markers labelled)\n",
                layer_1.cpu, layer_1.wall, layer.stats().markers_per_frame(), still_model.markers.size());
    std::printf("      OpenCV baseline  1 thread %7.0f [%6.0f]   %u threads %7.0f [%6.0f]   huecap %.1fx / %.1fx\n",
                base_1.cpu, base_1.wall, threads, base_n.cpu, base_n.wall, whole_1.cpu / base_1.cpu,
                whole_n.cpu / base_n.cpu);
}

}  // namespace

int main() {
    const MarkerColourSet colours = default_marker_colours();
    const auto start = Clock::now();
    const auto lut = std::make_shared<const MarkerClassLut>(colours.classes, colours.model, true);
    std::printf("huecap front-end benchmark\nclass table (2^24 entries, with wavelength codes) built in %.2f s\n",
                std::chrono::duration<double>(Clock::now() - start).count());
    run_resolution("VGA, the paper's rig", StereoRig::paper(), colours, lut);
    ParallelRigModel hd;
    hd.width = 1920;
    hd.height = 1080;
    hd.sensor_width_mm = 4.8;
    hd.sensor_height_mm = 2.7;
    run_resolution("Full HD", StereoRig::parallel(hd), colours, lut);
    return 0;
}
