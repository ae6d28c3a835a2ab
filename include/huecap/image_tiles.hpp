#pragma once
// A frame cut into 16 x 16 pixel tiles, one flag each (the last column and row of tiles are cut
// short where the frame's size is not a multiple of 16). Video frames are converted to BGR and
// scanned for marker colour only in the tiles that may hold it (stereo/yuv420_tiles.hpp,
// detect/class_runs.hpp): most of a frame is neutral background.
#include <cstdint>
#include <vector>

namespace huecap {

struct ImageTiles {
    static constexpr int kSize = 16;
    int columns = 0, rows = 0;
    std::vector<std::uint8_t> flags;  // rows x columns, row by row; 0 or 1

    // Tiles for a width x height frame, all flags `value`.
    void reset(int width, int height, std::uint8_t value = 0) {
        columns = (width + kSize - 1) / kSize;
        rows = (height + kSize - 1) / kSize;
        flags.assign(static_cast<std::size_t>(columns) * rows, value);
    }
    bool at(int column, int row) const { return flags[static_cast<std::size_t>(row) * columns + column] != 0; }
    bool any_in_row(int row) const {
        for (int c = 0; c < columns; ++c)
            if (at(c, row)) return true;
        return false;
    }
    // `out` = these tiles and every tile next to one of them (8 neighbours).
    void grown(ImageTiles& out) const {
        out.columns = columns;
        out.rows = rows;
        out.flags.assign(flags.size(), 0);
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < columns; ++c) {
                if (!at(c, r)) continue;
                for (int rr = r > 0 ? r - 1 : 0; rr <= r + 1 && rr < rows; ++rr)
                    for (int cc = c > 0 ? c - 1 : 0; cc <= c + 1 && cc < columns; ++cc)
                        out.flags[static_cast<std::size_t>(rr) * columns + cc] = 1;
            }
    }
};

}  // namespace huecap
