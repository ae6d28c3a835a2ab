#pragma once
// Where a 4:2:0 frame may hold colour, found from its planes before any conversion: the 16 x 16
// tiles in which some pixel, converted by yuv420_to_bgr, may have a chroma (its largest minus
// its smallest channel) of at least (its largest channel >> shift) + offset, the marker
// detector's first test (MarkerClassLut::ChromaBound). Every other tile certainly fails that
// test, so it need not be converted or scanned.
//
// Why it holds: the channel differences B - G, R - G, R - B are linear in a pixel's colour
// offsets (U - 128, V - 128) alone, largest 3.613 x max(|U - 128|, |V - 128|); a pixel's colour
// is a weighted mean of four samples, so it is no farther from neutral than the farthest of the
// tile's samples (and its neighbours'); rounding adds at most 1.3 levels (1.5 are allowed). The largest channel is
// at least the luma 1.164 (Y - 16) less 2 levels, and the tile's darkest luma bounds that.
#include "huecap/image_tiles.hpp"
#include "huecap/stereo/yuv420_to_bgr.hpp"

namespace huecap {

// Flags (1) the tiles that may pass, clears the others. `shift` 0..8, `offset` >= 0.
void yuv420_colour_tiles(const Yuv420Planes& in, int shift, int offset, ImageTiles& tiles, Yuv420Scratch& scratch);

}  // namespace huecap
