#include "huecap/detect/marker_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "huecap/detect/blob_measure.hpp"
#include "huecap/detect/class_runs.hpp"
#include "huecap/detect/merged_blob_split.hpp"
#include "huecap/colour/marker_class_lut_cache.hpp"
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

struct MarkerDetector::Workspace {
    explicit Workspace(std::size_t classes) : tables(classes) {}
    // Components method.
    std::vector<ClassRun> runs;
    std::vector<int> row_first_run;
    std::vector<int> parent;
    std::vector<int> component_of_root;
    std::vector<ClassComponent> components;
    std::vector<int> run_order;  // runs grouped by component (ClassComponent::first_run)
    std::vector<int> fill;
    MeasureWorkspace measure;
    // Paper method.
    cv::Mat codes;
    std::vector<std::uint8_t> row_has_code;
    struct TableEntry {
        double h, v;
        long pixels;
    };
    std::vector<std::vector<TableEntry>> tables;

    // Connected components (8-connected, same class) of `runs`, in row order of their first run.
    void label_runs();
};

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
    work_ = std::make_unique<Workspace>(lut_->classes().size());
}

MarkerDetector::MarkerDetector(const MarkerDetector& other)
    : lut_(other.lut_), options_(other.options_), work_(std::make_unique<Workspace>(lut_->classes().size())) {}

MarkerDetector& MarkerDetector::operator=(const MarkerDetector& other) {
    if (this != &other) {
        lut_ = other.lut_;
        options_ = other.options_;
        work_ = std::make_unique<Workspace>(lut_->classes().size());
    }
    return *this;
}

MarkerDetector::MarkerDetector(MarkerDetector&&) noexcept = default;
MarkerDetector& MarkerDetector::operator=(MarkerDetector&&) noexcept = default;
MarkerDetector::~MarkerDetector() = default;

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
        detect_components(bgr, nullptr, blobs);
}

void MarkerDetector::detect(const cv::Mat& bgr, const ImageTiles& where, std::vector<Blob>& blobs) {
    if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("marker detection needs an 8-bit, 3-channel BGR image");
    if (options_.centres == CentreMethod::paper) throw Error("marker detector: the paper's method reads whole frames");
    blobs.clear();
    detect_components(bgr, &where, blobs);
}

void MarkerDetector::Workspace::label_runs() {
    const int n = static_cast<int>(runs.size());
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
    const int rows = static_cast<int>(row_first_run.size()) - 1;
    for (int r = 1; r < rows; ++r) {
        int p = row_first_run[r - 1];
        const int p_end = row_first_run[r];
        for (int c = row_first_run[r]; c < row_first_run[r + 1]; ++c) {
            const ClassRun& cur = runs[c];
            // 8-connected: a run above touches if it reaches column x0 - 1 .. x1.
            while (p < p_end && runs[p].x1 < cur.x0) ++p;
            for (int q = p; q < p_end && runs[q].x0 <= cur.x1; ++q)
                if (runs[q].colour_class == cur.colour_class) unite(parent, q, c);
        }
    }
    components.clear();
    component_of_root.assign(n, -1);
    for (int i = 0; i < n; ++i) {
        const int root = find_root(parent, i);
        const ClassRun& run = runs[i];
        int& k = component_of_root[root];
        if (k < 0) {
            k = static_cast<int>(components.size());
            ClassComponent c;
            c.root = root;
            c.colour_class = run.colour_class;
            c.x0 = run.x0;
            c.x1 = run.x1 - 1;
            c.y0 = c.y1 = run.y;
            components.push_back(c);
        }
        ClassComponent& c = components[k];
        c.count += run.x1 - run.x0;
        c.x0 = std::min(c.x0, run.x0);
        c.x1 = std::max(c.x1, run.x1 - 1);
        c.y1 = run.y;
        ++c.run_count;
    }
    int next = 0;
    for (auto& c : components) {
        c.first_run = next;
        next += c.run_count;
    }
    run_order.resize(n);
    fill.assign(components.size(), 0);
    for (int i = 0; i < n; ++i) {
        const int k = component_of_root[find_root(parent, i)];
        run_order[components[k].first_run + fill[k]++] = i;
    }
}

void MarkerDetector::detect_components(const cv::Mat& bgr, const ImageTiles* where, std::vector<Blob>& blobs) {
    Workspace& w = *work_;
    if (where)
        extract_class_runs(bgr, *lut_, *where, w.runs, w.row_first_run);
    else
        extract_class_runs(bgr, *lut_, 0, bgr.rows, w.runs, w.row_first_run);
    w.label_runs();
    const int fringe = options_.fringe_px;
    MeasureWorkspace& ws = w.measure;
    for (const ClassComponent& c : w.components) {
        if (c.count < options_.min_area || c.count > options_.max_area) continue;
        // The coverage-weighted centroid of the component (see the header), in the steps of
        // blob_measure.hpp.
        const BlobWindow window = blob_window(c, fringe, bgr.cols, bgr.rows);
        paint_component_mask(w.runs, w.run_order, c, window, ws.mask);
        chessboard_distance(ws.mask, window.w, window.h, ws.distance);
        CoverageSums sums;
        const long deep = split_window(bgr, *lut_, window, fringe, ws, sums);
        estimate_background(c, window, fringe, ws);
        if (!stands_out(bgr, window, ws, options_.min_contrast)) continue;
        spread_reference_colour(bgr, window, fringe, deep, ws);
        weigh_fringe(bgr, *lut_, window, ws, sums);
        const CoverageShape shape = coverage_shape(sums);
        if (!(shape.weight > 0.0)) continue;
        const bool clipped = c.x0 == 0 || c.y0 == 0 || c.x1 == bgr.cols - 1 || c.y1 == bgr.rows - 1;
        // Two markers of this colour merged into one blob: one blob per disc (merged_blob_split.hpp).
        const bool split_tried = !clipped && shape.roundness < options_.merged_split_max_roundness;
        if (split_tried) {
            const MergedSplit split = split_merged_blob(window, sums, shape, ws, options_.merged_split);
            if (split.ok) {
                for (std::size_t k = 0; k < 2; ++k) {
                    Blob blob;
                    blob.centre = split.centre[k];
                    blob.radius = split.radius[k];
                    blob.area = split.area[k];
                    blob.visible_fraction = std::min(1.0, split.area[k] / (kPi * split.radius[k] * split.radius[k]));
                    blob.colour_class = c.colour_class;
                    blob.roundness = shape.roundness;
                    blob.split = true;
                    blob.confidence = std::min(1.0, static_cast<double>(c.count) / (8.0 * std::max(1.0, options_.min_area))) *
                                      (1.0 - 0.5 * split.rms_px / options_.merged_split.max_rms_px);
                    blobs.push_back(blob);
                }
                continue;
            }
        }
        // Less round than one marker and not split: markers merged, kept only as such when it
        // covers at least two discs of the smallest radius the split resolves.
        const bool merged = !clipped && shape.roundness < options_.min_roundness;
        const double two_discs = 2 * kPi * options_.merged_split.min_radius_px * options_.merged_split.min_radius_px;
        if (merged && (shape.roundness < options_.min_merged_roundness || shape.weight < two_discs)) continue;

        Blob blob;
        blob.centre = shape.centre;
        blob.radius = std::sqrt(shape.weight / kPi);
        blob.visible_fraction = 1.0;
        blob.merged = merged;
        // A blob this round is whole enough for its centroid.
        if (!merged && (clipped || shape.roundness < options_.partial_disc_max_roundness)) {
            const PartialDisc disc = recover_partial_disc(window, shape, options_.partial_disc_min_hidden_rays, ws, split_tried);
            if (disc.ok) {
                blob.centre = disc.centre;
                blob.centroid_offset = shape.centre - disc.centre;
                blob.radius = disc.radius;
                blob.visible_fraction = disc.visible_fraction;
            }
        }
        blob.colour_class = c.colour_class;
        blob.area = shape.weight;
        blob.roundness = shape.roundness;
        blob.clipped = clipped;
        blob.confidence = marker_confidence(shape, c.count, options_.min_area, clipped);
        blobs.push_back(blob);
    }
}

void MarkerDetector::detect_paper(const cv::Mat& bgr, std::vector<Blob>& blobs) {
    Workspace& w = *work_;
    classify_pixels(bgr, *lut_, w.codes, true);
    const int half = options_.paper_window / 2;
    const int width = bgr.cols, height = bgr.rows;
    w.row_has_code.assign(height, 0);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = w.codes.ptr<std::uint8_t>(y);
        w.row_has_code[y] = std::any_of(row, row + width, [](std::uint8_t v) { return v != MarkerClassLut::kNoWavelength; });
    }
    for (auto& t : w.tables) t.clear();
    const double d_thr2 = options_.paper_distance_threshold_px * options_.paper_distance_threshold_px;
    std::uint8_t window[81];
    for (int y = 0; y < height; ++y) {
        bool near_code = false;
        for (int dy = -half; dy <= half; ++dy)
            if (y + dy >= 0 && y + dy < height && w.row_has_code[y + dy]) near_code = true;
        if (!near_code) continue;
        for (int x = 0; x < width; ++x) {
            // Step 1: the neighbours' wavelengths (the pixel itself first, so it wins ties).
            int n = 0;
            bool any = false;
            window[n++] = w.codes.at<std::uint8_t>(y, x);
            for (int dy = -half; dy <= half; ++dy) {
                if (y + dy < 0 || y + dy >= height) continue;
                const std::uint8_t* row = w.codes.ptr<std::uint8_t>(y + dy);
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
            auto& table = w.tables[cls];
            double best = 1e300;
            Workspace::TableEntry* nearest = nullptr;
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
    for (size_t k = 0; k < w.tables.size(); ++k)
        for (const auto& e : w.tables[k]) {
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
