#include "huecap/detect/blob_measure.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace huecap {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

BlobWindow blob_window(const ClassComponent& c, int fringe_px, int image_width, int image_height) {
    const int margin = blob_window_margin(fringe_px);
    BlobWindow win;
    win.x0 = std::max(0, c.x0 - margin);
    win.y0 = std::max(0, c.y0 - margin);
    win.w = std::min(image_width - 1, c.x1 + margin) - win.x0 + 1;
    win.h = std::min(image_height - 1, c.y1 + margin) - win.y0 + 1;
    return win;
}

void paint_component_mask(const std::vector<ClassRun>& runs, const std::vector<int>& run_order, const ClassComponent& c,
                          const BlobWindow& window, std::vector<std::uint8_t>& mask) {
    mask.assign(static_cast<std::size_t>(window.size()), 0);
    for (int k = 0; k < c.run_count; ++k) {
        const ClassRun& run = runs[static_cast<std::size_t>(run_order[static_cast<std::size_t>(c.first_run + k)])];
        std::fill_n(mask.begin() + (run.y - window.y0) * window.w + (run.x0 - window.x0), run.x1 - run.x0, std::uint8_t{1});
    }
}

namespace {

// row[x] = min(row[x], near[x - 1] + 1, near[x] + 1, near[x + 1] + 1): the three neighbours in
// the row `near` (above in the forward pass, below in the backward one).
void relax_from_row(std::uint8_t* row, const std::uint8_t* near, int w) {
    const auto relaxed = [](int here, int d) { return static_cast<std::uint8_t>(std::min(here, d + 1)); };
    for (int x = 0; x < w; ++x) row[x] = relaxed(row[x], near[x]);
    for (int x = 1; x < w; ++x) row[x] = relaxed(row[x], near[x - 1]);
    for (int x = 0; x + 1 < w; ++x) row[x] = relaxed(row[x], near[x + 1]);
}

}  // namespace

void chessboard_distance(const std::vector<std::uint8_t>& mask, int w, int h, std::vector<std::uint8_t>& distance) {
    // The two chamfer passes, each row first from the row already done (a loop the compiler
    // vectorises), then along itself: the same minima as relaxing pixel by pixel.
    const int n = w * h;
    distance.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) distance[i] = mask[i] ? 0 : 255;
    std::uint8_t* d = distance.data();
    for (int y = 0; y < h; ++y) {
        std::uint8_t* row = d + static_cast<std::ptrdiff_t>(y) * w;
        if (y > 0) relax_from_row(row, row - w, w);
        for (int x = 1; x < w; ++x)
            if (row[x - 1] + 1 < row[x]) row[x] = static_cast<std::uint8_t>(row[x - 1] + 1);
    }
    for (int y = h - 1; y >= 0; --y) {
        std::uint8_t* row = d + static_cast<std::ptrdiff_t>(y) * w;
        if (y + 1 < h) relax_from_row(row, row + w, w);
        for (int x = w - 2; x >= 0; --x)
            if (row[x + 1] + 1 < row[x]) row[x] = static_cast<std::uint8_t>(row[x + 1] + 1);
    }
}

long split_window(const cv::Mat& bgr, const MarkerClassLut& lut, const BlobWindow& window, int fringe_px,
                  MeasureWorkspace& ws, CoverageSums& sums) {
    const int w = window.w, h = window.h;
    std::vector<std::uint8_t>& mask = ws.mask;
    ws.fringe.clear();
    ws.fringe_xy.clear();
    ws.ring.clear();
    ws.coverage.assign(static_cast<std::size_t>(window.size()), 0.0f);
    long deep = 0;
    CoverageSums acc = sums;  // summed in registers, not through the caller's memory
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* row = bgr.ptr<std::uint8_t>(window.y0 + y) + 3 * window.x0;  // no division per pixel
        for (int x = 0; x < w; ++x) {
            const int i = y * w + x;
            const int d = ws.distance[i];
            if (d == 0 && x > 0 && y > 0 && x + 1 < w && y + 1 < h && mask[i - 1] && mask[i + 1] && mask[i - w - 1] &&
                mask[i - w] && mask[i - w + 1] && mask[i + w - 1] && mask[i + w] && mask[i + w + 1]) {
                mask[i] = 2;
                ++deep;
                ws.coverage[static_cast<std::size_t>(i)] = 1.0f;
                acc.add(window.x0 + x, window.y0 + y, 1.0);
            } else if (d <= fringe_px) {
                ws.fringe.push_back(i);
                ws.fringe_xy.push_back({x, y});
            } else if (d <= fringe_px + 2) {
                const std::uint8_t* p = row + 3 * x;
                if (lut.fast_class_of(p[2], p[1], p[0]) != MarkerClassLut::kNoClass) continue;
                const Eigen::Vector2f q = opponent_chroma(p);
                ws.ring.push_back({float(x), float(y), q.x(), q.y()});
            }
        }
    }
    sums = acc;
    return deep;
}

namespace {

// The value nth_element would put at values[n / 2]. Opponent chroma from 8-bit colour is a
// multiple of one half, within +-255, so the values are counted by half steps over their range
// (no branch on the data to mispredict); any other values are selected by nth_element.
float middle_value(std::vector<float>& values, std::vector<int>& counts) {
    const std::size_t middle = values.size() / 2;
    const auto [low, high] = std::minmax_element(values.begin(), values.end());
    const float lowest = *low, highest = *high;
    bool halves = lowest >= -255.0f && highest <= 255.0f;
    for (std::size_t i = 0; halves && i < values.size(); ++i) halves = 2.0f * values[i] == std::floor(2.0f * values[i]);
    if (!halves) {
        std::nth_element(values.begin(), values.begin() + static_cast<long>(middle), values.end());
        return values[middle];
    }
    const int base = static_cast<int>(2.0f * lowest);
    counts.assign(static_cast<std::size_t>(static_cast<int>(2.0f * highest) - base + 1), 0);
    for (const float v : values) ++counts[static_cast<std::size_t>(static_cast<int>(2.0f * v) - base)];
    std::size_t seen = 0, key = 0;
    while ((seen += static_cast<std::size_t>(counts[key])) <= middle) ++key;
    return 0.5f * static_cast<float>(base + static_cast<int>(key));
}

}  // namespace

void estimate_background(const ClassComponent& c, const BlobWindow& window, int fringe_px, MeasureWorkspace& ws) {
    // Per direction from the blob the mean of the ring pixels there, so a background that
    // changes around the marker (a gradient, a body's edge, a neighbouring object) is taken from
    // the side each fringe pixel is on.
    LocalBackground& bg = ws.background;
    bg.usable = fringe_px > 0 && ws.ring.size() >= 8;
    bg.bins.cx = c.x0 - window.x0 + 0.5f * (c.x1 - c.x0);
    bg.bins.cy = c.y0 - window.y0 + 0.5f * (c.y1 - c.y0);
    bg.bins.count = std::clamp(static_cast<int>(ws.ring.size() / 3), 8, 64);
    bg.median = Eigen::Vector2f::Zero();
    bg.noise = 0.0f;
    bg.bin_q.assign(static_cast<std::size_t>(bg.bins.count), Eigen::Vector3f::Zero());
    if (!bg.usable) return;
    for (int k = 0; k < 2; ++k) {
        ws.scratch.clear();
        for (const auto& r : ws.ring) ws.scratch.push_back(r[2 + k]);
        bg.median[k] = middle_value(ws.scratch, ws.counts);
    }
    float noise = 0.0f;  // in a register, not through the workspace
    for (const auto& r : ws.ring) {
        noise += std::abs(r[2] - bg.median.x()) + std::abs(r[3] - bg.median.y());
        bg.bin_q[static_cast<std::size_t>(bg.bins.of(r[0], r[1]))] += Eigen::Vector3f(r[2], r[3], 1.0f);
    }
    bg.noise = noise / static_cast<float>(ws.ring.size());
    // Empty bins borrow from the nearest filled neighbour (z counts the hops + 1 once filled).
    const int bins = bg.bins.count;
    int filled = 0;
    for (auto& b : bg.bin_q)
        if (b.z() > 0) {
            b = Eigen::Vector3f(b.x() / b.z(), b.y() / b.z(), 1.0f);
            ++filled;
        }
    for (int step = 1; filled < bins && step <= bins; ++step)
        for (int i = 0; i < bins; ++i) {
            if (bg.bin_q[i].z() > 0) continue;
            for (const int j : {(i + bins - 1) % bins, (i + 1) % bins})
                if (bg.bin_q[j].z() > 0 && bg.bin_q[j].z() <= step) {
                    bg.bin_q[i] = Eigen::Vector3f(bg.bin_q[j].x(), bg.bin_q[j].y(), float(step + 1));
                    ++filled;
                    break;
                }
        }
}

bool stands_out(const cv::Mat& bgr, const BlobWindow& window, const MeasureWorkspace& ws, double min_contrast) {
    const LocalBackground& bg = ws.background;
    if (!bg.usable) return true;
    Eigen::Vector2f contrast = Eigen::Vector2f::Zero();
    long count = 0;
    for (int y = 0; y < window.h; ++y) {
        const std::uint8_t* row = bgr.ptr<std::uint8_t>(window.y0 + y) + 3 * window.x0;
        const std::uint8_t* mask = ws.mask.data() + static_cast<std::ptrdiff_t>(y) * window.w;
        for (int x = 0; x < window.w; ++x) {
            if (!mask[x]) continue;
            contrast += opponent_chroma(row + 3 * x) - bg.at_xy(x, y);
            ++count;
        }
    }
    return !(contrast.norm() / static_cast<float>(count) < std::max(float(min_contrast), 2.0f * bg.noise));
}

void spread_reference_colour(const cv::Mat& bgr, const BlobWindow& window, int fringe_px, long deep, MeasureWorkspace& ws) {
    const int n = window.size(), w = window.w, h = window.h;
    ws.reference.resize(static_cast<std::size_t>(n));
    ws.known.assign(static_cast<std::size_t>(n), 0);
    if (!ws.background.usable) return;
    if (deep > 0) {
        for (int y = 0; y < h; ++y) {
            const std::uint8_t* row = bgr.ptr<std::uint8_t>(window.y0 + y) + 3 * window.x0;  // no division per pixel
            for (int x = 0; x < w; ++x)
                if (ws.mask[y * w + x] == 2) {
                    ws.reference[y * w + x] = opponent_chroma(row + 3 * x);
                    ws.known[y * w + x] = 1;
                }
        }
        // The 8 neighbours row by row (the pixel itself is not known yet, so it never counts).
        const std::array<int, 8> around{-w - 1, -w, -w + 1, -1, 1, w - 1, w, w + 1};
        // Each pass visits only the fringe pixels not known yet (a pass reads what the passes
        // before it made known, so the order within one does not matter).
        std::vector<int>& pending = ws.pending;
        pending.resize(ws.fringe.size());
        std::iota(pending.begin(), pending.end(), 0);
        for (int pass = 1; pass <= fringe_px + 2 && !pending.empty(); ++pass) {
            std::size_t still = 0;
            for (const int f : pending) {
                const int i = ws.fringe[static_cast<std::size_t>(f)];
                const int x = ws.fringe_xy[f][0], y = ws.fringe_xy[f][1];
                Eigen::Vector2f sum = Eigen::Vector2f::Zero();
                int known = 0;
                // Known before this pass: 1..pass (0 is unknown, pass + 1 known in this pass).
                const auto counts = [&](int j) { return static_cast<unsigned>(ws.known[j]) - 1u < static_cast<unsigned>(pass); };
                if (x > 0 && y > 0 && x + 1 < w && y + 1 < h) {  // all 8 neighbours exist
                    for (const int o : around)
                        if (counts(i + o)) {
                            sum += ws.reference[i + o];
                            ++known;
                        }
                } else {
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const int nx = x + dx, ny = y + dy;
                            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                            const int j = i + dy * w + dx;
                            if (!counts(j)) continue;
                            sum += ws.reference[j];
                            ++known;
                        }
                }
                if (known == 0) {
                    pending[still++] = f;
                    continue;
                }
                ws.reference[i] = sum / float(known);
                ws.known[i] = static_cast<std::uint8_t>(pass + 1);
            }
            pending.resize(still);
        }
        return;
    }
    // Too small for a deep pixel: the blob pixel farthest from the background stands for all.
    float best = -1.0f;
    Eigen::Vector2f ref = Eigen::Vector2f::Zero();
    for (int i = 0; i < n; ++i) {
        if (!ws.mask[i]) continue;
        const Eigen::Vector2f q = opponent_chroma(window.pixel(bgr, i));
        const float d = (q - ws.background.median).squaredNorm();
        if (d > best) {
            best = d;
            ref = q;
        }
    }
    for (const int i : ws.fringe) {
        ws.reference[i] = ref;
        ws.known[i] = 1;
    }
}

void weigh_fringe(const cv::Mat& bgr, const MarkerClassLut& lut, const BlobWindow& window, MeasureWorkspace& ws,
                  CoverageSums& sums) {
    const LocalBackground& bg = ws.background;
    CoverageSums acc = sums;  // summed in registers, not through the caller's memory
    for (std::size_t f = 0; f < ws.fringe.size(); ++f) {
        const int i = ws.fringe[f], x = ws.fringe_xy[f][0], y = ws.fringe_xy[f][1];
        const bool in_blob = ws.mask[i] != 0;
        const std::uint8_t* p = bgr.ptr<std::uint8_t>(window.y0 + y) + 3 * (window.x0 + x);
        if (!in_blob && lut.fast_class_of(p[2], p[1], p[0]) != MarkerClassLut::kNoClass) continue;  // another marker
        double weight = in_blob ? 1.0 : 0.0;
        if (bg.usable && ws.known[i]) {
            const Eigen::Vector2f q = opponent_chroma(p);
            float best_residual = 1e30f;
            for (const Eigen::Vector2f& b : {bg.at_xy(x, y), bg.median}) {
                const Eigen::Vector2f e = ws.reference[i] - b;
                const float den = e.squaredNorm();
                if (den <= 1.0f) continue;
                const float a = (q - b).dot(e) / den;
                const float residual = (q - b - a * e).squaredNorm();
                if (residual < best_residual) {
                    best_residual = residual;
                    weight = std::clamp(a, 0.0f, 1.0f);
                }
            }
        }
        if (weight > 0.0) {
            ws.coverage[static_cast<std::size_t>(i)] = static_cast<float>(weight);
            acc.add(window.x0 + x, window.y0 + y, weight);
        }
    }
    sums = acc;
}

CoverageShape coverage_shape(const CoverageSums& s) {
    CoverageShape shape;
    shape.weight = s.sw;
    if (!(s.sw > 0.0)) return shape;
    const double cx = s.sx / s.sw, cy = s.sy / s.sw;
    // Second moments (+1/12 per axis: a pixel is a unit square, not a point).
    const double vxx = s.sxx / s.sw - cx * cx + 1.0 / 12, vyy = s.syy / s.sw - cy * cy + 1.0 / 12,
                 vxy = s.sxy / s.sw - cx * cy;
    const double mean = 0.5 * (vxx + vyy), dev = std::sqrt(0.25 * (vxx - vyy) * (vxx - vyy) + vxy * vxy);
    const double major = mean + dev, minor = std::max(0.0, mean - dev);
    shape.centre = {cx, cy};
    shape.roundness = major > 0 ? std::sqrt(minor / major) : 0.0;
    // A filled ellipse with these moments has area 4 pi sqrt(major minor).
    shape.fill = major > 0 ? s.sw / (4.0 * kPi * std::sqrt(major * minor) + 1e-12) : 0.0;
    return shape;
}

PartialDisc recover_partial_disc(const BlobWindow& window, const CoverageShape& shape, int min_hidden_rays,
                                 MeasureWorkspace& ws, bool merged_outline_traced) {
    PartialDisc out;
    if (merged_outline_traced) {
        every_other_ray(ws.outline, ws.disc_outline);
    } else {
        ws.disc_outline.clear();
        ray_outline(ws.coverage, window.w, window.h, Eigen::Vector2d(window.x0, window.y0), shape.centre, kDiscOutlineRays,
                    ws.disc_outline);
    }
    const DiscFit disc = fit_visible_disc(ws.disc_outline);
    if (!disc.ok || disc.hidden < min_hidden_rays) return out;
    out.ok = true;
    out.centre = disc.centre;
    out.radius = disc.radius;
    out.visible_fraction = std::min(1.0, shape.weight / (kPi * disc.radius * disc.radius));
    return out;
}

double marker_confidence(const CoverageShape& shape, long pixels, double min_area, bool clipped) {
    const double size_score = std::min(1.0, static_cast<double>(pixels) / (4.0 * std::max(1.0, min_area)));
    const double fill_score = std::clamp(1.0 - 2.0 * std::abs(shape.fill - 1.0), 0.0, 1.0);
    return std::clamp(shape.roundness, 0.0, 1.0) * (0.5 + 0.5 * fill_score) * size_score * (clipped ? 0.5 : 1.0);
}

}  // namespace huecap
