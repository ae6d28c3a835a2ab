#include "huecap/stereo/yuv420_colour_tiles.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "huecap/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace huecap {

namespace {

constexpr int kTile = ImageTiles::kSize;

// Per darkest luma of a tile, the smallest chroma the test asks of any of its pixels, times
// 1000; compared with 3613 x (largest colour offset) + 1500.
std::array<int, 256> least_needed(int shift, int offset) {
    std::array<int, 256> need{};
    for (int y = 0; y < 256; ++y) {
        const int top = std::clamp(static_cast<int>(std::floor(1.164383 * (y - 16))) - 2, 0, 255);
        need[static_cast<std::size_t>(y)] = 1000 * ((top >> shift) + offset);
    }
    return need;
}

// dark[x] = min(dark[x], luma[x]) for x < n.
void darkest_of(const std::uint8_t* luma, int n, std::uint8_t* dark) {
    int x = 0;
#if defined(__SSE2__)
    for (; x + 16 <= n; x += 16) {
        const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(luma + x));
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(dark + x));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dark + x), _mm_min_epu8(a, b));
    }
#endif
    for (; x < n; ++x) dark[x] = std::min(dark[x], luma[x]);
}

// far[i] = max(far[i], |u[i] - 128|, |v[i] - 128|) for i < n.
void farthest_of(const std::uint8_t* u, const std::uint8_t* v, int n, std::uint8_t* far) {
    int i = 0;
#if defined(__SSE2__)
    const __m128i neutral = _mm_set1_epi8(static_cast<char>(128));
    const auto offset = [&](__m128i c) { return _mm_max_epu8(_mm_subs_epu8(c, neutral), _mm_subs_epu8(neutral, c)); };
    for (; i + 16 <= n; i += 16) {
        const __m128i a = offset(_mm_loadu_si128(reinterpret_cast<const __m128i*>(u + i)));
        const __m128i b = offset(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + i)));
        const __m128i f = _mm_loadu_si128(reinterpret_cast<const __m128i*>(far + i));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(far + i), _mm_max_epu8(f, _mm_max_epu8(a, b)));
    }
#endif
    for (; i < n; ++i)
        far[i] = static_cast<std::uint8_t>(std::max({int(far[i]), std::abs(u[i] - 128), std::abs(v[i] - 128)}));
}

#if defined(__SSE2__)
// The 16 bytes of `v` folded into byte 0 by `pick` (_mm_min_epu8 or _mm_max_epu8), halving the
// width each step.
template <__m128i (*pick)(__m128i, __m128i)>
std::uint8_t fold_bytes(__m128i v) {
    v = pick(v, _mm_srli_si128(v, 8));
    v = pick(v, _mm_srli_si128(v, 4));
    v = pick(v, _mm_srli_si128(v, 2));
    v = pick(v, _mm_srli_si128(v, 1));
    return static_cast<std::uint8_t>(_mm_cvtsi128_si32(v) & 0xFF);
}

__m128i min_bytes(__m128i a, __m128i b) { return _mm_min_epu8(a, b); }
__m128i max_bytes(__m128i a, __m128i b) { return _mm_max_epu8(a, b); }
std::uint8_t smallest_byte(__m128i v) { return fold_bytes<min_bytes>(v); }
std::uint8_t largest_byte(__m128i v) { return fold_bytes<max_bytes>(v); }
#endif

}  // namespace

void yuv420_colour_tiles(const Yuv420Planes& in, int shift, int offset, ImageTiles& tiles, Yuv420Scratch& scratch) {
    check_planes(in);
    if (shift < 0 || shift > 8 || offset < 0) throw Error("colour tiles: shift must be 0..8 and offset at least 0");
    tiles.reset(in.width, in.height);
    const std::array<int, 256> need = least_needed(shift, offset);
    const int half_w = in.width / 2, half_h = in.height / 2;
    // Per column of a tile row: the darkest luma, and the largest colour offset over the tile
    // row's colour rows and the one either side of them (a pixel's colour also draws on those).
    scratch.darkest.resize(static_cast<std::size_t>(in.width));
    scratch.farthest.resize(static_cast<std::size_t>(half_w));
    std::uint8_t* const darkest = scratch.darkest.data();
    std::uint8_t* const farthest = scratch.farthest.data();
    for (int row = 0; row < tiles.rows; ++row) {
        const int y0 = row * kTile, y1 = std::min(in.height, y0 + kTile);
        std::copy_n(in.y + static_cast<std::ptrdiff_t>(y0) * in.y_stride, in.width, darkest);
        for (int y = y0 + 1; y < y1; ++y) darkest_of(in.y + static_cast<std::ptrdiff_t>(y) * in.y_stride, in.width, darkest);
        std::fill_n(farthest, half_w, std::uint8_t{0});
        const int j0 = std::max(0, y0 / 2 - 1), j1 = std::min(half_h, y1 / 2 + 1);
        for (int j = j0; j < j1; ++j)
            farthest_of(in.u + static_cast<std::ptrdiff_t>(j) * in.uv_stride, in.v + static_cast<std::ptrdiff_t>(j) * in.uv_stride,
                        half_w, farthest);
        for (int column = 0; column < tiles.columns; ++column) {
            const int x0 = column * kTile, x1 = std::min(in.width, x0 + kTile);
            const int i0 = std::max(0, x0 / 2 - 1), i1 = std::min(half_w, x1 / 2 + 1);
            std::uint8_t dark, far;
#if defined(__SSE2__)
            if (x1 - x0 == kTile && i0 + 16 <= half_w) {
                // The tile's 16 luma columns are one vector; its 10 colour columns the first 10
                // bytes of one (the rest cleared: 0 never raises a maximum).
                dark = smallest_byte(_mm_loadu_si128(reinterpret_cast<const __m128i*>(darkest + x0)));
                const __m128i first_ten = _mm_set_epi32(0, 0xFFFF, -1, -1);
                const int count = i1 - i0;  // 9 at the left edge, else 10
                const __m128i keep = count == 10 ? first_ten : _mm_srli_si128(first_ten, 1);
                far = largest_byte(_mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(farthest + i0)), keep));
            } else
#endif
            {
                dark = *std::min_element(darkest + x0, darkest + x1);
                far = *std::max_element(farthest + i0, farthest + i1);
            }
            if (3613 * far + 1500 >= need[dark]) tiles.flags[static_cast<std::size_t>(row) * tiles.columns + column] = 1;
        }
    }
}

}  // namespace huecap
