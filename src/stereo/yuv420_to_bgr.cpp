#include "huecap/stereo/yuv420_to_bgr.hpp"

#include <algorithm>
#include <array>

#include "huecap/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#include <tmmintrin.h>
#endif

namespace huecap {

namespace {

// BT.601 video range: R = 1.164383 (Y - 16) + 1.596027 (V - 128),
// G = 1.164383 (Y - 16) - 0.391762 (U - 128) - 0.812968 (V - 128), B = 1.164383 (Y - 16) + 2.017232 (U - 128).
// Both paths below compute in 1/64 steps: luma (Y - 16) * 74.52, colour (8 x its offset) times
// the coefficient * 8.
inline std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); }

struct Bgr {
    std::uint8_t b, g, r;
};

// One pixel from luma and the colour offsets at 8 x scale (-1024..1016).
inline Bgr pixel(int y, int u8, int v8) {
    const int luma = std::max(0, y - 16) * 38154 >> 9;  // (Y - 16) * 1.164383 * 64
    return {clamp8((luma + (u8 * 16384 >> 11) * 2 + (u8 * 282 >> 11) + 32) >> 6),
            clamp8((luma - (u8 * 6419 >> 11) - (v8 * 13320 >> 11) + 32) >> 6),
            clamp8((luma + (v8 * 26149 >> 11) + 32) >> 6)};
}

// Pixels x0..width-1 of one row, one at a time (the row's tail, and builds without SSE2).
void convert_tail(const std::uint8_t* y, const std::int16_t* u, const std::int16_t* v, int x0, int width, std::uint8_t* out) {
    for (int x = x0; x < width; ++x) {
        const int i = x / 2, side = x % 2 ? i + 1 : i - 1;
        const int u8 = ((3 * u[i] + u[side] + 1) >> 1) - 1024;
        const int v8 = ((3 * v[i] + v[side] + 1) >> 1) - 1024;
        const Bgr p = pixel(y[x], u8, v8);
        out[3 * x] = p.b;
        out[3 * x + 1] = p.g;
        out[3 * x + 2] = p.r;
    }
}

// One output row. `u`, `v`: the colour rows interpolated vertically, 4 x the sample, one per
// colour column, with copies of the first at u[-1] and of the last after it. Colour samples sit
// between two columns, as ffmpeg's encoder puts them: column 2i weighs sample i by 3/4 and
// i - 1 by 1/4, column 2i + 1 sample i by 3/4 and i + 1 by 1/4; colour at 8 x its value.
// Returns how many leading pixels it left in `planar` (blue, green, red rows of `width` bytes
// each) for the caller to interleave; it wrote the rest to `out` itself.
int convert_row(const std::uint8_t* y, const std::int16_t* u, const std::int16_t* v, int width, std::uint8_t* planar,
                std::uint8_t* out) {
    int x = 0;
#if defined(__SSE2__)
    const __m128i low_byte = _mm_set1_epi16(0x00FF), sixteen = _mm_set1_epi8(16), offset = _mm_set1_epi16(1024),
                  one = _mm_set1_epi16(1);
    const __m128i k_luma = _mm_set1_epi16(static_cast<short>(38154)), k_rv = _mm_set1_epi16(26149),
                  k_gu = _mm_set1_epi16(6419), k_gv = _mm_set1_epi16(13320), k_bu = _mm_set1_epi16(16384),
                  k_bu_rest = _mm_set1_epi16(282), half = _mm_set1_epi16(32);
    for (; x + 16 <= width; x += 16) {
        const int i = x / 2;
        const __m128i y16 = _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(y + x)), sixteen);
        // (Y - 16) * 128 * 38154 / 65536 = (Y - 16) * 1.164383 * 64, for even and odd pixels.
        const __m128i luma_even = _mm_mulhi_epu16(_mm_slli_epi16(_mm_and_si128(y16, low_byte), 7), k_luma);
        const __m128i luma_odd = _mm_mulhi_epu16(_mm_slli_epi16(_mm_srli_epi16(y16, 8), 7), k_luma);
        // Colour offsets at 8 x scale, times 32 so that mulhi by (coefficient * 2048) gives 1/64 steps.
        const auto colour = [&](const std::int16_t* c, __m128i& even, __m128i& odd) {
            const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i));
            const __m128i three = _mm_add_epi16(_mm_add_epi16(here, here), _mm_add_epi16(here, one));
            const __m128i before = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i - 1));
            const __m128i after = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i + 1));
            even = _mm_slli_epi16(_mm_sub_epi16(_mm_srai_epi16(_mm_add_epi16(three, before), 1), offset), 5);
            odd = _mm_slli_epi16(_mm_sub_epi16(_mm_srai_epi16(_mm_add_epi16(three, after), 1), offset), 5);
        };
        __m128i u_even, u_odd, v_even, v_odd;
        colour(u, u_even, u_odd);
        colour(v, v_even, v_odd);
        const auto channels = [&](__m128i luma, __m128i u32, __m128i v32, __m128i& b, __m128i& g, __m128i& r) {
            // 2.017232 x 8 x 2048 = 33050 does not fit a signed 16-bit factor: 2 x 16384 + 282.
            const __m128i bu = _mm_adds_epi16(_mm_add_epi16(_mm_mulhi_epi16(u32, k_bu), _mm_mulhi_epi16(u32, k_bu)),
                                              _mm_mulhi_epi16(u32, k_bu_rest));
            b = _mm_srai_epi16(_mm_adds_epi16(_mm_adds_epi16(luma, bu), half), 6);
            g = _mm_srai_epi16(_mm_adds_epi16(_mm_subs_epi16(_mm_subs_epi16(luma, _mm_mulhi_epi16(u32, k_gu)),
                                                             _mm_mulhi_epi16(v32, k_gv)), half), 6);
            r = _mm_srai_epi16(_mm_adds_epi16(_mm_adds_epi16(luma, _mm_mulhi_epi16(v32, k_rv)), half), 6);
        };
        __m128i be, ge, re, bo, go, ro;
        channels(luma_even, u_even, v_even, be, ge, re);
        channels(luma_odd, u_odd, v_odd, bo, go, ro);
        // Saturate to bytes and put even and odd pixels back in order.
        const auto order = [](__m128i even, __m128i odd) {
            return _mm_unpacklo_epi8(_mm_packus_epi16(even, even), _mm_packus_epi16(odd, odd));
        };
        _mm_storeu_si128(reinterpret_cast<__m128i*>(planar + x), order(be, bo));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(planar + width + x), order(ge, go));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(planar + 2 * width + x), order(re, ro));
    }
#endif
    convert_tail(y, u, v, x, width, out);
    return x;
}

// Blue, green and red rows of n bytes (planar[0..n), [width..), [2 width..)) to BGR pixels.
void interleave_plain(const std::uint8_t* planar, int width, int n, std::uint8_t* out) {
    for (int x = 0; x < n; ++x) {
        out[3 * x] = planar[x];
        out[3 * x + 1] = planar[width + x];
        out[3 * x + 2] = planar[2 * width + x];
    }
}

#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
// The same with SSSE3 byte shuffles, 16 pixels a step (n is a multiple of 16): each 16 output
// bytes gather their blue, green and red bytes from the three rows.
__attribute__((target("ssse3"))) void interleave_ssse3(const std::uint8_t* planar, int width, int n, std::uint8_t* out) {
    alignas(16) static const auto masks = [] {
        std::array<std::array<std::array<std::uint8_t, 16>, 3>, 3> m{};  // [output block][channel][byte]
        for (int block = 0; block < 3; ++block)
            for (int k = 0; k < 16; ++k)
                for (int c = 0; c < 3; ++c) {
                    const int t = 16 * block + k;
                    m[block][c][k] = t % 3 == c ? static_cast<std::uint8_t>(t / 3) : 0x80;
                }
        return m;
    }();
    for (int x = 0; x < n; x += 16) {
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(planar + x));
        const __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(planar + width + x));
        const __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(planar + 2 * width + x));
        for (int block = 0; block < 3; ++block) {
            const auto mask = [&](int c) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(masks[block][c].data())); };
            const __m128i bytes = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(b, mask(0)), _mm_shuffle_epi8(g, mask(1))),
                                               _mm_shuffle_epi8(r, mask(2)));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 3 * x + 16 * block), bytes);
        }
    }
}
#endif

using Interleave = void (*)(const std::uint8_t*, int, int, std::uint8_t*);

Interleave best_interleave() {
#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
    if (__builtin_cpu_supports("ssse3")) return interleave_ssse3;
#endif
    return interleave_plain;
}

// Colour row for output row r, columns [c0, c1) of it (clipped to the plane): samples sit
// halfway between luma rows 2j and 2j + 1, so row 2j weighs sample row j by 3/4 and row j - 1 by
// 1/4, row 2j + 1 row j by 3/4 and j + 1 by 1/4. At the plane's edges the first sample is copied
// to out[-1] and the last to the eight after it (the vector loads read up to 8 past).
void vertical(const std::uint8_t* plane, int stride, int rows, int r, int half, int c0, int c1, std::int16_t* out) {
    const int j = r / 2;
    const int k = std::clamp(r % 2 ? j + 1 : j - 1, 0, rows - 1);
    const std::uint8_t* a = plane + static_cast<std::ptrdiff_t>(j) * stride;
    const std::uint8_t* b = plane + static_cast<std::ptrdiff_t>(k) * stride;
    const int begin = std::max(0, c0), end = std::min(half, c1);
    for (int i = begin; i < end; ++i) out[i] = static_cast<std::int16_t>(3 * a[i] + b[i]);
    if (c0 <= 0) out[-1] = static_cast<std::int16_t>(3 * a[0] + b[0]);
    if (c1 >= half)
        for (int i = half; i < half + 8; ++i) out[i] = static_cast<std::int16_t>(3 * a[half - 1] + b[half - 1]);
}

void prepare(const Yuv420Planes& in, cv::Mat& bgr, Yuv420Scratch& scratch) {
    check_planes(in);
    bgr.create(in.height, in.width, CV_8UC3);
    const auto half = static_cast<std::size_t>(in.width / 2);
    scratch.u_row.resize(half + 9);  // one before, eight after
    scratch.v_row.resize(half + 9);
    scratch.planar.resize(static_cast<std::size_t>(in.width) * 3);
}

// Pixels [x0, x1) of output row r; x0 even. Each pixel comes out the same whatever span it is
// converted in.
void convert_span(const Yuv420Planes& in, int r, int x0, int x1, cv::Mat& bgr, Yuv420Scratch& scratch) {
    const int half = in.width / 2, chroma_rows = in.height / 2;
    std::int16_t* u = scratch.u_row.data() + 1;
    std::int16_t* v = scratch.v_row.data() + 1;
    // Pixel x reads colour columns x / 2 - 1 .. x / 2 + 1, and the vector path up to x1 / 2.
    vertical(in.u, in.uv_stride, chroma_rows, r, half, x0 / 2 - 1, x1 / 2 + 1, u);
    vertical(in.v, in.uv_stride, chroma_rows, r, half, x0 / 2 - 1, x1 / 2 + 1, v);
    static const Interleave interleave = best_interleave();
    std::uint8_t* out = bgr.ptr<std::uint8_t>(r) + 3 * x0;
    const int planar = convert_row(in.y + static_cast<std::ptrdiff_t>(r) * in.y_stride + x0, u + x0 / 2, v + x0 / 2,
                                   x1 - x0, scratch.planar.data(), out);
    interleave(scratch.planar.data(), x1 - x0, planar, out);
}

}  // namespace

void check_planes(const Yuv420Planes& in) {
    if (in.width <= 0 || in.height <= 0 || in.width % 2 || in.height % 2)
        throw Error("4:2:0 frame of " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                    ": expected an even width and height");
}

void yuv420_to_bgr(const Yuv420Planes& in, cv::Mat& bgr, Yuv420Scratch& scratch) {
    prepare(in, bgr, scratch);
    for (int r = 0; r < in.height; ++r) convert_span(in, r, 0, in.width, bgr, scratch);
}

void yuv420_to_bgr_tiles(const Yuv420Planes& in, const ImageTiles& tiles, cv::Mat& bgr, Yuv420Scratch& scratch) {
    prepare(in, bgr, scratch);
    if (!tiles.fits(in.width, in.height) || tiles.size % 2)
        throw Error("4:2:0 frame of " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                    ": its tiles are of another frame size, or odd");
    std::vector<std::pair<int, int>>& spans = scratch.spans;
    for (int row = 0; row < tiles.rows; ++row) {
        // The row of tiles as spans of consecutive flagged tiles, each a multiple of 16 pixels
        // wide where it can be (so it runs wholly on the vector path): widened by up to 8.
        spans.clear();
        tiles.for_each_span(row, in.width, [&](int x0, int x1) {
            if ((x1 - x0) % 16 == 8) {
                if (x1 + 8 <= in.width) x1 += 8;
                else if (x0 >= 8) x0 -= 8;
            }
            spans.emplace_back(x0, x1);
        });
        const int r1 = std::min(in.height, (row + 1) * tiles.size);
        for (int r = row * tiles.size; r < r1; ++r)
            for (const auto& [x0, x1] : spans) convert_span(in, r, x0, x1, bgr, scratch);
    }
}

}  // namespace huecap
