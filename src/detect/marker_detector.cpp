#include "huecap/detect/marker_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "huecap/colour/marker_class_lut_cache.hpp"
#include "huecap/error.hpp"

namespace huecap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kOutlineRays = 48;  // for the partial-disc fit

inline int find_root(std::vector<int>& parent, int i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

inline void unite(std::vector<int>& parent, int a, int b) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a == b) return;
    if (a < b)
        parent[b] = a;  // the earliest run stays the root: blobs come out in row order
    else
        parent[a] = b;
}

}  // namespace

CentreMethod centre_method_by_name(const std::string& name) {
    if (name == "components") return CentreMethod::components;
    if (name == "paper") return CentreMethod::paper;
    throw Error("unknown centre method '" + name + "': expected components or paper");
}

const char* centre_method_name(CentreMethod method) { return method == CentreMethod::paper ? "paper" : "components"; }

double paper_distance_threshold(double marker_spacing_mm, double distance_mm, double focal_mm, double pixels_per_mm) {
    return 0.5 * marker_spacing_mm * focal_mm / distance_mm * pixels_per_mm;
}

MarkerDetector::MarkerDetector(const MarkerColourSet& colours, DetectorOptions options)
    : MarkerDetector(cached_marker_class_lut(colours.classes, colours.model, options.centres == CentreMethod::paper).lut,
                     options) {}

MarkerDetector::MarkerDetector(std::shared_ptr<const MarkerClassLut> lut, DetectorOptions options)
    : lut_(std::move(lut)), options_(options) {
    if (!lut_) throw Error("marker detector: no class table");
    if (options_.centres == CentreMethod::paper && !lut_->has_wavelength_codes())
        throw Error("marker detector: the paper's method needs a class table built with wavelength codes");
    if (options_.paper_window < 1 || options_.paper_window % 2 == 0)
        throw Error("marker detector: the paper's neighbourhood must be odd (3 for 3 x 3)");
    if (options_.fringe_px < 0 || options_.fringe_px > 8) throw Error("marker detector: fringe must be 0..8 pixels");
    tables_.resize(lut_->classes().size());
}

std::vector<Blob> MarkerDetector::detect(const cv::Mat& bgr) {
    std::vector<Blob> blobs;
    detect(bgr, blobs);
    return blobs;
}

void MarkerDetector::detect(const cv::Mat& bgr, std::vector<Blob>& blobs) {
    if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("marker detection needs an 8-bit, 3-channel BGR image");
    blobs.clear();
    if (options_.centres == CentreMethod::paper)
        detect_paper(bgr, blobs);
    else
        detect_components(bgr, blobs);
}

void MarkerDetector::label_runs() {
    const int n = static_cast<int>(runs_.size());
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
    const int rows = static_cast<int>(row_first_run_.size()) - 1;
    for (int r = 1; r < rows; ++r) {
        int p = row_first_run_[r - 1];
        const int p_end = row_first_run_[r];
        for (int c = row_first_run_[r]; c < row_first_run_[r + 1]; ++c) {
            const ClassRun& cur = runs_[c];
            // 8-connected: a run above touches if it reaches column x0 - 1 .. x1.
            while (p < p_end && runs_[p].x1 < cur.x0) ++p;
            for (int q = p; q < p_end && runs_[q].x0 <= cur.x1; ++q)
                if (runs_[q].colour_class == cur.colour_class) unite(parent_, q, c);
        }
    }
    components_.clear();
    component_of_root_.assign(n, -1);
    for (int i = 0; i < n; ++i) {
        const int root = find_root(parent_, i);
        const ClassRun& run = runs_[i];
        int& k = component_of_root_[root];
        if (k < 0) {
            k = static_cast<int>(components_.size());
            Component c;
            c.root = root;
            c.colour_class = run.colour_class;
            c.x0 = run.x0;
            c.x1 = run.x1 - 1;
            c.y0 = c.y1 = run.y;
            components_.push_back(c);
        }
        Component& c = components_[k];
        c.count += run.x1 - run.x0;
        c.x0 = std::min(c.x0, run.x0);
        c.x1 = std::max(c.x1, run.x1 - 1);
        c.y1 = run.y;
        ++c.run_count;
    }
    int next = 0;
    for (auto& c : components_) {
        c.first_run = next;
        next += c.run_count;
    }
    runs_by_component_.resize(n);
    fill_.assign(components_.size(), 0);
    for (int i = 0; i < n; ++i) {
        const int k = component_of_root_[find_root(parent_, i)];
        runs_by_component_[components_[k].first_run + fill_[k]++] = i;
    }
}

void MarkerDetector::detect_components(const cv::Mat& bgr, std::vector<Blob>& blobs) {
    extract_class_runs(bgr, *lut_, 0, bgr.rows, runs_, row_first_run_);
    label_runs();
    for (const Component& c : components_) {
        if (c.count < options_.min_area || c.count > options_.max_area) continue;
        Blob blob;
        if (measure(bgr, c, blob)) blobs.push_back(blob);
    }
}

// The coverage-weighted centroid of one component (see the header), its roundness and confidence.
bool MarkerDetector::measure(const cv::Mat& bgr, const Component& c, Blob& blob) {
    const int fringe = options_.fringe_px;
    const int margin = fringe + 2;  // the fringe, then two rings of background
    const int wx0 = std::max(0, c.x0 - margin), wx1 = std::min(bgr.cols - 1, c.x1 + margin);
    const int wy0 = std::max(0, c.y0 - margin), wy1 = std::min(bgr.rows - 1, c.y1 + margin);
    const int w = wx1 - wx0 + 1, h = wy1 - wy0 + 1, n = w * h;
    const auto pixel = [&](int i) { return bgr.ptr<std::uint8_t>(wy0 + i / w) + 3 * (wx0 + i % w); };
    const MarkerClassLut& lut = *lut_;
    const auto class_at = [&](const std::uint8_t* p) { return lut.fast_class_of(p[2], p[1], p[0]); };
    // Unmixing works in an opponent-colour plane that drops brightness: q = (R - G, (R + G) / 2 - B).
    // Neutral surfaces of any brightness (grey body, shadows, background) all sit near q = 0, so
    // a marker's coverage is measured against them without modelling their shading.
    const auto chroma_plane = [](const std::uint8_t* p) {  // p is B, G, R
        return Eigen::Vector2f(float(p[2]) - float(p[1]), 0.5f * (float(p[2]) + float(p[1])) - float(p[0]));
    };

    // 1 = in the blob; chessboard distance to the blob (two-pass chamfer, exact for this metric).
    local_mask_.assign(static_cast<size_t>(n), 0);
    for (int k = 0; k < c.run_count; ++k) {
        const ClassRun& run = runs_[runs_by_component_[c.first_run + k]];
        std::fill_n(local_mask_.begin() + (run.y - wy0) * w + (run.x0 - wx0), run.x1 - run.x0, std::uint8_t{1});
    }
    local_distance_.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) local_distance_[i] = local_mask_[i] ? 0 : 255;
    const auto relax = [&](int i, int j) {
        if (local_distance_[j] + 1 < local_distance_[i]) local_distance_[i] = static_cast<std::uint8_t>(local_distance_[j] + 1);
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int i = y * w + x;
            if (x > 0) relax(i, i - 1);
            if (y > 0) {
                relax(i, i - w);
                if (x > 0) relax(i, i - w - 1);
                if (x + 1 < w) relax(i, i - w + 1);
            }
        }
    for (int y = h - 1; y >= 0; --y)
        for (int x = w - 1; x >= 0; --x) {
            const int i = y * w + x;
            if (x + 1 < w) relax(i, i + 1);
            if (y + 1 < h) {
                relax(i, i + w);
                if (x + 1 < w) relax(i, i + w + 1);
                if (x > 0) relax(i, i + w - 1);
            }
        }
    // Deep interior (2): blob pixels whose 8 neighbours are all in the blob, i.e. fully covered.
    // The fringe list: every other pixel within `fringe` of the blob, weighed by its coverage.
    fringe_list_.clear();
    ring_.clear();
    long deep = 0;
    double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    local_coverage_.assign(static_cast<size_t>(n), 0.0f);
    const auto add = [&](int i, double weight) {
        local_coverage_[static_cast<size_t>(i)] = static_cast<float>(weight);
        const double gx = wx0 + i % w, gy = wy0 + i / w;
        sw += weight;
        sx += weight * gx;
        sy += weight * gy;
        sxx += weight * gx * gx;
        syy += weight * gy * gy;
        sxy += weight * gx * gy;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int i = y * w + x;
            const int d = local_distance_[i];
            if (d == 0 && x > 0 && y > 0 && x + 1 < w && y + 1 < h && local_mask_[i - 1] && local_mask_[i + 1] &&
                local_mask_[i - w - 1] && local_mask_[i - w] && local_mask_[i - w + 1] && local_mask_[i + w - 1] &&
                local_mask_[i + w] && local_mask_[i + w + 1]) {
                local_mask_[i] = 2;
                ++deep;
                add(i, 1.0);
            } else if (d <= fringe) {
                fringe_list_.push_back(i);
            } else if (d <= fringe + 2 && class_at(pixel(i)) == MarkerClassLut::kNoClass) {
                const Eigen::Vector2f q = chroma_plane(pixel(i));
                ring_.push_back({float(x), float(y), q.x(), q.y()});
            }
        }

    // Local background: per direction from the blob (angular bins around the mask's centre) the
    // mean of the ring pixels there, so a background that changes around the marker (a gradient,
    // a body's edge, a neighbouring object) is taken from the side each fringe pixel is on; and
    // the ring's per-channel median with its noise (mean distance from that median).
    const bool unmix = fringe > 0 && ring_.size() >= 8;
    const float mcx = c.x0 - wx0 + 0.5f * (c.x1 - c.x0), mcy = c.y0 - wy0 + 0.5f * (c.y1 - c.y0);
    const int bins = std::clamp(static_cast<int>(ring_.size() / 3), 8, 64);
    const auto bin_of = [&](float x, float y) {
        // A pseudo-angle in [0, 4) that grows monotonically with the true one: no atan2.
        const float dx = x - mcx, dy = y - mcy, s = std::abs(dx) + std::abs(dy);
        if (s == 0.0f) return 0;
        const float a = dy >= 0 ? (dx >= 0 ? dy / s : 1.0f - dx / s) : (dx < 0 ? 2.0f - dy / s : 3.0f + dx / s);
        return std::min(bins - 1, static_cast<int>(a * 0.25f * bins));
    };
    Eigen::Vector2f median = Eigen::Vector2f::Zero();
    float noise_level = 0.0f;
    bin_q_.assign(static_cast<size_t>(bins), Eigen::Vector3f::Zero());
    if (unmix) {
        for (int k = 0; k < 2; ++k) {
            scratch_.clear();
            for (const auto& r : ring_) scratch_.push_back(r[2 + k]);
            std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<long>(scratch_.size() / 2), scratch_.end());
            median[k] = scratch_[scratch_.size() / 2];
        }
        for (const auto& r : ring_) {
            noise_level += std::abs(r[2] - median.x()) + std::abs(r[3] - median.y());
            bin_q_[bin_of(r[0], r[1])] += Eigen::Vector3f(r[2], r[3], 1.0f);
        }
        noise_level /= static_cast<float>(ring_.size());
        // Empty bins borrow from the nearest filled neighbour (z counts the hops + 1 once filled).
        int filled = 0;
        for (auto& b : bin_q_)
            if (b.z() > 0) {
                b = Eigen::Vector3f(b.x() / b.z(), b.y() / b.z(), 1.0f);
                ++filled;
            }
        for (int step = 1; filled < bins && step <= bins; ++step)
            for (int i = 0; i < bins; ++i) {
                if (bin_q_[i].z() > 0) continue;
                for (const int j : {(i + bins - 1) % bins, (i + 1) % bins})
                    if (bin_q_[j].z() > 0 && bin_q_[j].z() <= step) {
                        bin_q_[i] = Eigen::Vector3f(bin_q_[j].x(), bin_q_[j].y(), float(step + 1));
                        ++filled;
                        break;
                    }
            }
    }

    // A blob must stand out from its surroundings by more than their noise (a "blob" of noise on a
    // surface of nearly the class's hue does not).
    if (unmix) {
        Eigen::Vector2f contrast = Eigen::Vector2f::Zero();
        long count = 0;
        for (int i = 0; i < n; ++i) {
            if (!local_mask_[i]) continue;
            const Eigen::Vector3f& b = bin_q_[bin_of(float(i % w), float(i / w))];
            contrast += chroma_plane(pixel(i)) - Eigen::Vector2f(b.x(), b.y());
            ++count;
        }
        if (contrast.norm() / static_cast<float>(count) < std::max(float(options_.min_contrast), 2.0f * noise_level))
            return false;
    }

    // Reference marker colour per fringe pixel: spread outwards from the deep interior one ring
    // per pass as the mean of already known neighbours. Too small for a deep pixel: the blob pixel
    // farthest from the background stands for all.
    local_ref_.resize(static_cast<size_t>(n));
    local_known_.assign(static_cast<size_t>(n), 0);
    if (unmix) {
        if (deep > 0) {
            for (int i = 0; i < n; ++i)
                if (local_mask_[i] == 2) {
                    local_ref_[i] = chroma_plane(pixel(i));
                    local_known_[i] = 1;
                }
            for (int pass = 1; pass <= fringe + 2; ++pass)
                for (const int i : fringe_list_) {
                    if (local_known_[i]) continue;
                    const int x = i % w, y = i / w;
                    Eigen::Vector2f sum = Eigen::Vector2f::Zero();
                    int known = 0;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const int nx = x + dx, ny = y + dy;
                            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                            const int j = ny * w + nx;
                            if (local_known_[j] == 0 || local_known_[j] > pass) continue;
                            sum += local_ref_[j];
                            ++known;
                        }
                    if (known == 0) continue;
                    local_ref_[i] = sum / float(known);
                    local_known_[i] = static_cast<std::uint8_t>(pass + 1);
                }
        } else {
            float best = -1.0f;
            Eigen::Vector2f ref = Eigen::Vector2f::Zero();
            for (int i = 0; i < n; ++i) {
                if (!local_mask_[i]) continue;
                const Eigen::Vector2f q = chroma_plane(pixel(i));
                const float d = (q - median).squaredNorm();
                if (d > best) {
                    best = d;
                    ref = q;
                }
            }
            for (const int i : fringe_list_) {
                local_ref_[i] = ref;
                local_known_[i] = 1;
            }
        }
    }

    // Weigh the fringe by unmixed coverage: against the background on the pixel's side, or the
    // ring's median where that explains the pixel better (an object near the marker, not touching).
    for (const int i : fringe_list_) {
        const bool in_blob = local_mask_[i] != 0;
        const std::uint8_t* p = pixel(i);
        if (!in_blob && class_at(p) != MarkerClassLut::kNoClass) continue;  // another marker
        double weight = in_blob ? 1.0 : 0.0;
        if (unmix && local_known_[i]) {
            const Eigen::Vector2f q = chroma_plane(p);
            const Eigen::Vector3f& side = bin_q_[bin_of(float(i % w), float(i / w))];
            float best_residual = 1e30f;
            for (const Eigen::Vector2f& b : {Eigen::Vector2f(side.x(), side.y()), median}) {
                const Eigen::Vector2f e = local_ref_[i] - b;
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
        if (weight > 0.0) add(i, weight);
    }
    if (!(sw > 0.0)) return false;

    const double cx = sx / sw, cy = sy / sw;
    // Second moments of the coverage (+1/12 per axis: a pixel is a unit square, not a point).
    const double vxx = sxx / sw - cx * cx + 1.0 / 12, vyy = syy / sw - cy * cy + 1.0 / 12, vxy = sxy / sw - cx * cy;
    const double mean = 0.5 * (vxx + vyy), dev = std::sqrt(0.25 * (vxx - vyy) * (vxx - vyy) + vxy * vxy);
    const double major = mean + dev, minor = std::max(0.0, mean - dev);
    const double roundness = major > 0 ? std::sqrt(minor / major) : 0.0;
    // A filled ellipse with these moments has area 4 pi sqrt(major minor).
    const double fill = major > 0 ? sw / (4.0 * kPi * std::sqrt(major * minor) + 1e-12) : 0.0;
    const bool clipped = c.x0 == 0 || c.y0 == 0 || c.x1 == bgr.cols - 1 || c.y1 == bgr.rows - 1;
    if (!clipped && roundness < options_.min_roundness) return false;

    // A marker partly hidden (by a limb in front, another marker or the image border) has its
    // centroid pulled towards the visible part: the circle through the visible outline gives
    // the whole disc's centre and size. A blob this round is whole enough for its centroid.
    blob.centre = {cx, cy};
    blob.radius = std::sqrt(sw / kPi);
    blob.visible_fraction = 1.0;
    if (clipped || roundness < options_.partial_disc_max_roundness) {
        outline_.clear();
        ray_outline(local_coverage_, w, h, Eigen::Vector2d(wx0, wy0), Eigen::Vector2d(cx, cy), kOutlineRays, outline_);
        const DiscFit disc = fit_visible_disc(outline_);
        if (disc.ok && disc.hidden >= options_.partial_disc_min_hidden_rays) {
            blob.centre = disc.centre;
            blob.radius = disc.radius;
            blob.visible_fraction = std::min(1.0, sw / (kPi * disc.radius * disc.radius));
        }
    }
    blob.colour_class = c.colour_class;
    blob.area = sw;
    blob.roundness = roundness;
    blob.clipped = clipped;
    const double size_score = std::min(1.0, static_cast<double>(c.count) / (4.0 * std::max(1.0, options_.min_area)));
    const double fill_score = std::clamp(1.0 - 2.0 * std::abs(fill - 1.0), 0.0, 1.0);
    blob.confidence = std::clamp(roundness, 0.0, 1.0) * (0.5 + 0.5 * fill_score) * size_score * (clipped ? 0.5 : 1.0);
    return true;
}

void MarkerDetector::detect_paper(const cv::Mat& bgr, std::vector<Blob>& blobs) {
    classify_pixels(bgr, *lut_, codes_, true);
    const int half = options_.paper_window / 2;
    const int width = bgr.cols, height = bgr.rows;
    row_has_code_.assign(height, 0);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = codes_.ptr<std::uint8_t>(y);
        row_has_code_[y] = std::any_of(row, row + width, [](std::uint8_t v) { return v != MarkerClassLut::kNoWavelength; });
    }
    for (auto& t : tables_) t.clear();
    const double d_thr2 = options_.paper_distance_threshold_px * options_.paper_distance_threshold_px;
    std::uint8_t window[81];
    for (int y = 0; y < height; ++y) {
        bool near_code = false;
        for (int dy = -half; dy <= half; ++dy)
            if (y + dy >= 0 && y + dy < height && row_has_code_[y + dy]) near_code = true;
        if (!near_code) continue;
        for (int x = 0; x < width; ++x) {
            // Step 1: the neighbours' wavelengths (the pixel itself first, so it wins ties).
            int n = 0;
            bool any = false;
            window[n++] = codes_.at<std::uint8_t>(y, x);
            for (int dy = -half; dy <= half; ++dy) {
                if (y + dy < 0 || y + dy >= height) continue;
                const std::uint8_t* row = codes_.ptr<std::uint8_t>(y + dy);
                for (int dx = -half; dx <= half; ++dx) {
                    if ((dx == 0 && dy == 0) || x + dx < 0 || x + dx >= width) continue;
                    window[n++] = row[x + dx];
                }
            }
            for (int i = 0; i < n; ++i) any |= window[i] != MarkerClassLut::kNoWavelength;
            if (!any) continue;
            // Step 2: the mode of their histogram is the local dominant wavelength.
            int best_count = 0;
            std::uint8_t mode = MarkerClassLut::kNoWavelength;
            for (int i = 0; i < n; ++i) {
                int count = 0;
                for (int j = 0; j < n; ++j) count += window[j] == window[i];
                if (count > best_count) {
                    best_count = count;
                    mode = window[i];
                }
            }
            const std::uint8_t cls = lut_->class_of_code(mode);
            if (mode == MarkerClassLut::kNoWavelength || cls == MarkerClassLut::kNoClass) continue;
            // Steps 3-6: nearest table entry (eq. 8); within d_thr move it halfway (eq. 9),
            // otherwise start a new entry.
            auto& table = tables_[cls];
            double best = 1e300;
            TableEntry* nearest = nullptr;
            for (auto& e : table) {
                const double d2 = (x - e.h) * (x - e.h) + (y - e.v) * (y - e.v);
                if (d2 < best) {
                    best = d2;
                    nearest = &e;
                }
            }
            if (nearest && best < d_thr2) {
                nearest->h = 0.5 * (nearest->h + x);
                nearest->v = 0.5 * (nearest->v + y);
                ++nearest->pixels;
            } else {
                table.push_back({static_cast<double>(x), static_cast<double>(y), 1});
            }
        }
    }
    for (size_t k = 0; k < tables_.size(); ++k)
        for (const auto& e : tables_[k]) {
            if (e.pixels < options_.min_area || e.pixels > options_.max_area) continue;
            Blob blob;
            blob.centre = {e.h, e.v};
            blob.colour_class = static_cast<int>(k);
            blob.area = static_cast<double>(e.pixels);
            blob.radius = std::sqrt(blob.area / kPi);
            blob.confidence = std::min(1.0, blob.area / (4.0 * std::max(1.0, options_.min_area)));
            blobs.push_back(blob);
        }
}

}  // namespace huecap
