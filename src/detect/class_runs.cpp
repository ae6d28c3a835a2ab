#include "huecap/detect/class_runs.hpp"

#include <algorithm>

#include "huecap/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace huecap {
namespace {

inline std::uint32_t bgr_index(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16;
}

void check_image(const cv::Mat& bgr) {
    if (bgr.type() != CV_8UC3) throw Error("marker detection needs an 8-bit, 3-channel BGR image");
}

// Calls visit(x) for every pixel of [x_begin, x_end) the bound admits and neutral(x_begin, x_end)
// for stretches it rejects, left to right. The row is `width` pixels long.
template <class Visit, class Neutral>
inline void scan_row(const std::uint8_t* row, int x_begin, int x_end, int width, const MarkerClassLut::ChromaBound& bound,
                     Visit&& visit, Neutral&& neutral) {
    int x = x_begin;
#if defined(__SSE2__)
    // Blocks of 5 pixels (15 bytes) read as 16 at offsets 0, 1 and 2: at lane 3j, max(v0, v1, v2)
    // is pixel j's brightest channel, and max(|v0 - v1|, |v0 - v2|, |v1 - v2|) its chroma.
    const __m128i offset = _mm_set1_epi8(static_cast<char>(std::clamp(bound.offset, 0, 255)));
    const __m128i keep = _mm_set1_epi8(static_cast<char>(0xFF >> std::clamp(bound.shift, 0, 8)));
    const __m128i shift = _mm_cvtsi32_si128(std::clamp(bound.shift, 0, 8));
    const __m128i zero = _mm_setzero_si128();
    for (; x + 5 <= x_end && x + 6 <= width; x += 5) {  // the loads reach one pixel past the block
        const std::uint8_t* p = row + 3 * x;
        const __m128i v0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
        const __m128i v1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 1));
        const __m128i v2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 2));
        const __m128i d1 = _mm_or_si128(_mm_subs_epu8(v0, v1), _mm_subs_epu8(v1, v0));
        const __m128i d2 = _mm_or_si128(_mm_subs_epu8(v0, v2), _mm_subs_epu8(v2, v0));
        const __m128i chroma = _mm_max_epu8(_mm_max_epu8(d1, d2), _mm_srli_si128(d1, 1));
        const __m128i top = _mm_max_epu8(_mm_max_epu8(v0, v1), v2);
        const __m128i needed = _mm_adds_epu8(_mm_and_si128(_mm_srl_epi16(top, shift), keep), offset);
        const int admitted = _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_subs_epu8(needed, chroma), zero)) & 0x1249;
        if (!admitted) {
            neutral(x, x + 5);
            continue;
        }
        for (int k = 0; k < 5; ++k) {
            if (admitted >> (3 * k) & 1)
                visit(x + k);
            else
                neutral(x + k, x + k + 1);
        }
    }
#endif
    for (; x < x_end; ++x) {
        const std::uint8_t* p = row + 3 * x;
        const int top = std::max({p[0], p[1], p[2]});
        if (bound.admits(top, top - std::min({p[0], p[1], p[2]})))
            visit(x);
        else
            neutral(x, x + 1);
    }
}

// Appends the runs of pixels [x_begin, x_end) of one row `width` pixels long.
void row_runs(const std::uint8_t* row, int x_begin, int x_end, int width, int y, const MarkerClassLut& lut,
              std::vector<ClassRun>& runs) {
    int open_class = MarkerClassLut::kNoClass, open_x = 0;
    auto close = [&](int x) {
        if (open_class != MarkerClassLut::kNoClass) runs.push_back({open_x, x, y, open_class});
    };
    scan_row(
        row, x_begin, x_end, width, lut.marker_chroma_bound(),
        [&](int x) {
            const std::uint8_t* p = row + 3 * x;
            const int c = lut.fast_class_of(p[2], p[1], p[0]);
            if (c == open_class) return;
            close(x);
            open_class = c;
            open_x = x;
        },
        [&](int x_begin, int) {
            close(x_begin);
            open_class = MarkerClassLut::kNoClass;
        });
    close(x_end);
}

}  // namespace

void extract_class_runs(const cv::Mat& bgr, const MarkerClassLut& lut, int row_begin, int row_end,
                        std::vector<ClassRun>& runs, std::vector<int>& row_first_run) {
    check_image(bgr);
    runs.clear();
    row_first_run.clear();
    for (int y = row_begin; y < row_end; ++y) {
        row_first_run.push_back(static_cast<int>(runs.size()));
        row_runs(bgr.ptr<std::uint8_t>(y), 0, bgr.cols, bgr.cols, y, lut, runs);
    }
    row_first_run.push_back(static_cast<int>(runs.size()));
}

void extract_class_runs(const cv::Mat& bgr, const MarkerClassLut& lut, const ImageTiles& where, std::vector<ClassRun>& runs,
                        std::vector<int>& row_first_run) {
    check_image(bgr);
    if (!where.fits(bgr.cols, bgr.rows))
        throw Error("class runs: the tiles are of another image size");
    runs.clear();
    row_first_run.clear();
    for (int y = 0; y < bgr.rows; ++y) {
        row_first_run.push_back(static_cast<int>(runs.size()));
        // Consecutive tiles scan as one span: a run may cross between them.
        where.for_each_span(y / where.size, bgr.cols,
                            [&](int x0, int x1) { row_runs(bgr.ptr<std::uint8_t>(y), x0, x1, bgr.cols, y, lut, runs); });
    }
    row_first_run.push_back(static_cast<int>(runs.size()));
}

void classify_pixels(const cv::Mat& bgr, const MarkerClassLut& lut, cv::Mat& classes, bool codes) {
    check_image(bgr);
    if (codes && !lut.has_wavelength_codes()) throw Error("classify_pixels: the table has no wavelength codes");
    classes.create(bgr.rows, bgr.cols, CV_8UC1);
    const std::uint8_t* table = codes ? lut.wavelength_table() : lut.class_table();
    const std::uint8_t empty = codes ? MarkerClassLut::kNoWavelength : MarkerClassLut::kNoClass;
    const MarkerClassLut::ChromaBound& bound = codes ? lut.code_chroma_bound() : lut.marker_chroma_bound();
    for (int y = 0; y < bgr.rows; ++y) {
        const std::uint8_t* in = bgr.ptr<std::uint8_t>(y);
        std::uint8_t* out = classes.ptr<std::uint8_t>(y);
        scan_row(
            in, 0, bgr.cols, bgr.cols, bound, [&](int x) { out[x] = table[bgr_index(in + 3 * x)]; },
            [&](int x_begin, int x_end) { std::fill(out + x_begin, out + x_end, empty); });
    }
}

}  // namespace huecap
