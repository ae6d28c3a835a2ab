#pragma once
// A frame cut into square tiles (16 x 16 pixels unless said), one flag each; the last column
// and row of tiles are cut short where the frame's size is not a multiple of the tile's. Video
// frames are scanned for marker colour only in the 16-pixel tiles that may hold it
// (stereo/yuv420_colour_tiles.hpp, detect/class_runs.hpp), and converted to BGR only in those
// and in 8-pixel tiles around them: most of a frame is neutral background.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace huecap {

struct ImageTiles {
    static constexpr int kSize = 16;
    int size = kSize;  // pixels a side; even
    int columns = 0, rows = 0;
    std::vector<std::uint8_t> flags;  // rows x columns, row by row; 0 or 1

    // Tiles of `tile_size` for a width x height frame, all flags `value`.
    void reset(int width, int height, std::uint8_t value = 0, int tile_size = kSize) {
        size = tile_size;
        columns = (width + size - 1) / size;
        rows = (height + size - 1) / size;
        flags.assign(static_cast<std::size_t>(columns) * rows, value);
    }
    bool fits(int width, int height) const { return columns == (width + size - 1) / size && rows == (height + size - 1) / size; }
    bool at(int column, int row) const { return flags[static_cast<std::size_t>(row) * columns + column] != 0; }

    // visit(x0, x1) for each stretch of consecutive flagged tiles in tile row `row`, left to
    // right: pixels x0 .. x1 - 1 of a frame `width` pixels wide.
    template <class Visit>
    void for_each_span(int row, int width, Visit&& visit) const {
        for (int c = 0; c < columns;) {
            if (!at(c, row)) {
                ++c;
                continue;
            }
            int end = c + 1;
            while (end < columns && at(end, row)) ++end;
            visit(c * size, std::min(width, end * size));
            c = end;
        }
    }

    // `out` = tiles of `fine_size` (dividing `size`) over a width x height frame flagging every
    // pixel of these tiles and every pixel within `margin` of one.
    void around(int width, int height, int margin, int fine_size, ImageTiles& out) const {
        out.reset(width, height, 0, fine_size);
        const int ring = (margin + fine_size - 1) / fine_size, per = size / fine_size;
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < columns; ++c) {
                if (!at(c, r)) continue;
                const int r1 = std::min(out.rows, (r + 1) * per + ring), c1 = std::min(out.columns, (c + 1) * per + ring);
                for (int rr = std::max(0, r * per - ring); rr < r1; ++rr)
                    std::fill(out.flags.begin() + static_cast<std::ptrdiff_t>(rr) * out.columns + std::max(0, c * per - ring),
                              out.flags.begin() + static_cast<std::ptrdiff_t>(rr) * out.columns + c1, std::uint8_t{1});
            }
    }
};

}  // namespace huecap
