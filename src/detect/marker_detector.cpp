#include "huecap/detect/marker_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "huecap/error.hpp"

namespace huecap {
namespace {

constexpr double kPi = 3.14159265358979323846;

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
    : MarkerDetector(std::make_shared<const MarkerClassLut>(colours.classes, colours.model,
                                                            options.centres == CentreMethod::paper),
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
    const int w = wx1 - wx0 + 1, h = wy1 - wy0 + 1;
    const auto at = [w](int x, int y) { return y * w + x; };
    const auto pixel = [&](int lx, int ly) { return bgr.ptr<std::uint8_t>(wy0 + ly) + 3 * (wx0 + lx); };

    // 1 = in the blob, 2 = deep interior (all 8 neighbours in the blob too: fully covered).
    local_mask_.assign(static_cast<size_t>(w) * h, 0);
    for (int k = 0; k < c.run_count; ++k) {
        const ClassRun& run = runs_[runs_by_component_[c.first_run + k]];
        std::fill_n(local_mask_.begin() + at(run.x0 - wx0, run.y - wy0), run.x1 - run.x0, std::uint8_t{1});
    }
    bool any_deep = false;
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            if (!local_mask_[at(x, y)]) continue;
            bool deep = true;
            for (int dy = -1; dy <= 1 && deep; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (!local_mask_[at(x + dx, y + dy)]) {
                        deep = false;
                        break;
                    }
            if (deep) {
                local_mask_[at(x, y)] = 2;
                any_deep = true;
            }
        }

    // Unmixing works in an opponent-colour plane that drops brightness: q = (R - G, (R + G) / 2 - B).
    // Neutral surfaces of any brightness (grey body, shadows, background) all sit near q = 0, so a
    // marker's coverage is measured against them without modelling their shading.
    const auto chroma_plane = [](const std::uint8_t* p) {  // p is B, G, R
        return Eigen::Vector2d(double(p[2]) - p[1], 0.5 * (double(p[2]) + p[1]) - p[0]);
    };
    const std::uint8_t* table = lut_->class_table();
    const auto class_at = [&](const std::uint8_t* p) {
        return table[std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16];
    };
    // Chessboard distance to the blob (two-pass chamfer, exact for this metric).
    local_distance_.assign(static_cast<size_t>(w) * h, 255);
    for (int i = 0; i < w * h; ++i)
        if (local_mask_[i]) local_distance_[i] = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int d = local_distance_[at(x, y)];
            if (x > 0) d = std::min(d, local_distance_[at(x - 1, y)] + 1);
            if (y > 0) {
                d = std::min(d, local_distance_[at(x, y - 1)] + 1);
                if (x > 0) d = std::min(d, local_distance_[at(x - 1, y - 1)] + 1);
                if (x + 1 < w) d = std::min(d, local_distance_[at(x + 1, y - 1)] + 1);
            }
            local_distance_[at(x, y)] = static_cast<std::uint8_t>(std::min(d, 255));
        }
    for (int y = h - 1; y >= 0; --y)
        for (int x = w - 1; x >= 0; --x) {
            int d = local_distance_[at(x, y)];
            if (x + 1 < w) d = std::min(d, local_distance_[at(x + 1, y)] + 1);
            if (y + 1 < h) {
                d = std::min(d, local_distance_[at(x, y + 1)] + 1);
                if (x + 1 < w) d = std::min(d, local_distance_[at(x + 1, y + 1)] + 1);
                if (x > 0) d = std::min(d, local_distance_[at(x - 1, y + 1)] + 1);
            }
            local_distance_[at(x, y)] = static_cast<std::uint8_t>(d);
        }
    // The background ring: pixels just beyond the fringe that no class claims.
    ring_.clear();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int d = local_distance_[at(x, y)];
            if (d <= fringe || d > fringe + 2) continue;
            const std::uint8_t* p = pixel(x, y);
            if (class_at(p) != MarkerClassLut::kNoClass) continue;
            const Eigen::Vector2d q = chroma_plane(p);
            ring_.push_back({double(x), double(y), q.x(), q.y(), 1.0});
        }
    // Local background: per direction from the blob (angular bins around the mask's centre) the
    // mean of the ring pixels there, so a background that changes around the marker (a gradient,
    // a body's edge, a neighbouring object) is taken from the side each fringe pixel is on. The
    // ring's noise is its median distance from its per-channel median.
    const bool unmix = fringe > 0 && ring_.size() >= 8;
    double noise_level = 0.0;
    const double mcx = c.x0 - wx0 + 0.5 * (c.x1 - c.x0), mcy = c.y0 - wy0 + 0.5 * (c.y1 - c.y0);
    const int bins = std::clamp(static_cast<int>(ring_.size() / 3), 8, 64);
    bin_q_.assign(static_cast<size_t>(bins), Eigen::Vector3d::Zero());
    const auto bin_of = [&](double x, double y) {
        const double a = std::atan2(y - mcy, x - mcx);
        return std::clamp(static_cast<int>((a + kPi) / (2 * kPi) * bins), 0, bins - 1);
    };
    Eigen::Vector2d median = Eigen::Vector2d::Zero();
    if (unmix) {
        for (int k = 0; k < 2; ++k) {
            residual_.clear();
            for (const auto& r : ring_) residual_.push_back(r[2 + k]);
            std::nth_element(residual_.begin(), residual_.begin() + static_cast<long>(residual_.size() / 2), residual_.end());
            median[k] = residual_[residual_.size() / 2];
        }
        residual_.clear();
        for (const auto& r : ring_) residual_.push_back(std::hypot(r[2] - median.x(), r[3] - median.y()));
        sorted_residual_.assign(residual_.begin(), residual_.end());
        std::nth_element(sorted_residual_.begin(), sorted_residual_.begin() + static_cast<long>(sorted_residual_.size() / 2),
                         sorted_residual_.end());
        noise_level = sorted_residual_[sorted_residual_.size() / 2];
        for (size_t i = 0; i < ring_.size(); ++i) {
            Eigen::Vector3d& b = bin_q_[bin_of(ring_[i][0], ring_[i][1])];
            b += Eigen::Vector3d(ring_[i][2], ring_[i][3], 1.0);
        }
        // Empty bins borrow from the nearest filled ones; with none at all, the median.
        int filled = 0;
        for (auto& b : bin_q_)
            if (b.z() > 0) {
                b /= b.z();
                ++filled;
            }
        if (filled == 0)
            for (auto& b : bin_q_) b = Eigen::Vector3d(median.x(), median.y(), 1.0);
        for (int step = 0; step < bins && filled < bins; ++step) {
            for (int i = 0; i < bins; ++i) {
                if (bin_q_[i].z() > 0) continue;
                const Eigen::Vector3d& l = bin_q_[(i + bins - 1) % bins];
                const Eigen::Vector3d& r = bin_q_[(i + 1) % bins];
                if (l.z() > 0 && l.z() <= step + 1) bin_q_[i] = Eigen::Vector3d(l.x(), l.y(), step + 2);
                else if (r.z() > 0 && r.z() <= step + 1) bin_q_[i] = Eigen::Vector3d(r.x(), r.y(), step + 2);
                if (bin_q_[i].z() > 0) ++filled;
            }
        }
    }
    const auto background_at = [&](int x, int y) {
        const Eigen::Vector3d& b = bin_q_[bin_of(x, y)];
        return Eigen::Vector2d(b.x(), b.y());
    };

    // Reference marker colour per pixel: the deep interior's own colour, spread outwards one
    // ring per pass as the mean of already known neighbours. Also the blob's mean colour.
    local_ref_.assign(static_cast<size_t>(w) * h * 2, 0.0f);
    local_known_.assign(static_cast<size_t>(w) * h, 0);
    Eigen::Vector2d contrast_sum = Eigen::Vector2d::Zero();
    long contrast_n = 0;
    for (int i = 0; i < w * h; ++i) {
        if (!local_mask_[i]) continue;
        contrast_sum += chroma_plane(pixel(i % w, i / w)) - background_at(i % w, i / w);
        ++contrast_n;
    }
    // A blob must stand out from its surroundings by more than their noise.
    if (unmix && contrast_sum.norm() / std::max(1L, contrast_n) < std::max(options_.min_contrast, 2.5 * noise_level))
        return false;
    if (unmix) {
        if (any_deep) {
            for (int i = 0; i < w * h; ++i)
                if (local_mask_[i] == 2) {
                    const Eigen::Vector2d q = chroma_plane(pixel(i % w, i / w));
                    local_ref_[2 * i] = static_cast<float>(q.x());
                    local_ref_[2 * i + 1] = static_cast<float>(q.y());
                    local_known_[i] = 1;
                }
            for (int pass = 1; pass <= fringe + 2; ++pass) {
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        if (local_known_[at(x, y)]) continue;
                        float sum[2] = {0, 0};
                        int n = 0;
                        for (int dy = -1; dy <= 1; ++dy)
                            for (int dx = -1; dx <= 1; ++dx) {
                                const int nx = x + dx, ny = y + dy;
                                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                                const std::uint8_t k = local_known_[at(nx, ny)];
                                if (k == 0 || k > pass) continue;
                                sum[0] += local_ref_[2 * at(nx, ny)];
                                sum[1] += local_ref_[2 * at(nx, ny) + 1];
                                ++n;
                            }
                        if (n == 0) continue;
                        local_ref_[2 * at(x, y)] = sum[0] / n;
                        local_ref_[2 * at(x, y) + 1] = sum[1] / n;
                        local_known_[at(x, y)] = static_cast<std::uint8_t>(pass + 1);
                    }
            }
        } else {
            // Too small for a fully covered pixel: the blob pixel farthest from the background.
            double best = -1.0;
            Eigen::Vector2d ref = Eigen::Vector2d::Zero();
            for (int i = 0; i < w * h; ++i) {
                if (!local_mask_[i]) continue;
                const Eigen::Vector2d q = chroma_plane(pixel(i % w, i / w));
                const double d = (q - background_at(i % w, i / w)).squaredNorm();
                if (d > best) {
                    best = d;
                    ref = q;
                }
            }
            for (int i = 0; i < w * h; ++i) {
                local_ref_[2 * i] = static_cast<float>(ref.x());
                local_ref_[2 * i + 1] = static_cast<float>(ref.y());
                local_known_[i] = 1;
            }
        }
    }

    // Weigh every pixel within `fringe` of the blob by its unmixed coverage.
    double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t m = local_mask_[at(x, y)];
            double weight = 0.0;
            if (m == 2) {
                weight = 1.0;
            } else if (!unmix) {
                weight = m ? 1.0 : 0.0;
            } else {
                if (local_distance_[at(x, y)] > fringe) continue;
                const std::uint8_t* p = pixel(x, y);
                if (!m && class_at(p) != MarkerClassLut::kNoClass) continue;  // another marker
                if (!local_known_[at(x, y)]) {
                    weight = m ? 1.0 : 0.0;
                } else {
                    // Unmix against the background on this side, or the ring's median where that
                    // explains the pixel better (an object near the marker but not touching it).
                    const Eigen::Vector2d q = chroma_plane(p);
                    const Eigen::Vector2d ref(local_ref_[2 * at(x, y)], local_ref_[2 * at(x, y) + 1]);
                    double best_residual = 1e300;
                    weight = m ? 1.0 : 0.0;
                    for (const Eigen::Vector2d& b : {background_at(x, y), median}) {
                        const Eigen::Vector2d e = ref - b;
                        const double den = e.squaredNorm();
                        if (den <= 1.0) continue;
                        const double a = (q - b).dot(e) / den;
                        const double residual = (q - b - a * e).squaredNorm();
                        if (residual < best_residual) {
                            best_residual = residual;
                            weight = std::clamp(a, 0.0, 1.0);
                        }
                    }
                }
            }
            if (weight <= 0.0) continue;
            const double gx = wx0 + x, gy = wy0 + y;
            sw += weight;
            sx += weight * gx;
            sy += weight * gy;
            sxx += weight * gx * gx;
            syy += weight * gy * gy;
            sxy += weight * gx * gy;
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

    blob.centre = {cx, cy};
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
            blob.confidence = std::min(1.0, blob.area / (4.0 * std::max(1.0, options_.min_area)));
            blobs.push_back(blob);
        }
}

}  // namespace huecap
