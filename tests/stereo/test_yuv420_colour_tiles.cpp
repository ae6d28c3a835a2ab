// Video frames are converted and scanned only in the tiles that may hold marker colour. Two
// promises are tested on random 4:2:0 frames of many sizes: a tile left unflagged by
// yuv420_colour_tiles has no pixel (as yuv420_to_bgr converts it) that passes the chroma test,
// for several bounds; and yuv420_to_bgr_tiles gives, in the tiles it converts, exactly the
// pixels of the whole conversion, touching no other.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "huecap/colour/marker_class_lut.hpp"
#include "huecap/stereo/yuv420_colour_tiles.hpp"
#include "huecap/stereo/yuv420_to_bgr.hpp"

using namespace huecap;

namespace {

struct Frame {
    int width, height;
    std::vector<std::uint8_t> y, u, v;
    Yuv420Planes planes() const { return {y.data(), u.data(), v.data(), width, width / 2, width, height}; }
};

// Luma anywhere in [luma_low, luma_high]; colour near neutral (within `noise`), with a few
// patches of strong colour.
Frame scene(int width, int height, int luma_low, int luma_high, int noise, int patches, std::mt19937& random) {
    Frame f{width, height, {}, {}, {}};
    f.y.resize(static_cast<std::size_t>(width) * height);
    f.u.resize(static_cast<std::size_t>(width / 2) * (height / 2));
    f.v.resize(f.u.size());
    std::uniform_int_distribution<int> luma(luma_low, luma_high), wobble(-noise, noise);
    for (auto& b : f.y) b = static_cast<std::uint8_t>(luma(random));
    for (std::size_t i = 0; i < f.u.size(); ++i) {
        f.u[i] = static_cast<std::uint8_t>(128 + wobble(random));
        f.v[i] = static_cast<std::uint8_t>(128 + wobble(random));
    }
    std::uniform_int_distribution<int> any(0, 255);
    for (int p = 0; p < patches; ++p) {
        const int cx = any(random) % (width / 2), cy = any(random) % (height / 2), r = 1 + any(random) % 5;
        const auto cu = static_cast<std::uint8_t>(any(random)), cv = static_cast<std::uint8_t>(any(random));
        for (int j = std::max(0, cy - r); j < std::min(height / 2, cy + r); ++j)
            for (int i = std::max(0, cx - r); i < std::min(width / 2, cx + r); ++i) {
                f.u[static_cast<std::size_t>(j) * (width / 2) + i] = cu;
                f.v[static_cast<std::size_t>(j) * (width / 2) + i] = cv;
            }
    }
    return f;
}

}  // namespace

TEST(Yuv420ColourTiles, NoPixelOfAnUnflaggedTilePassesTheChromaTest) {
    std::mt19937 random(5);
    Yuv420Scratch scratch;
    cv::Mat bgr;
    ImageTiles tiles;
    long checked = 0, flagged = 0, total = 0;
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{2, 2}, {18, 4}, {34, 30}, {64, 48}, {322, 182}, {640, 480}})
        for (const auto& [low, high, noise] : std::vector<std::array<int, 3>>{
                 {0, 40, 3}, {16, 80, 6}, {60, 200, 12}, {100, 140, 2}, {200, 255, 20}, {0, 255, 40}})
            for (const auto& [shift, offset] : std::vector<std::pair<int, int>>{{2, 5}, {1, 0}, {8, 0}, {3, 20}, {0, 2}}) {
                SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " luma " + std::to_string(low) + ".." +
                             std::to_string(high) + " noise " + std::to_string(noise) + " bound >> " + std::to_string(shift) +
                             " + " + std::to_string(offset));
                const Frame f = scene(w, h, low, high, noise, 6, random);
                yuv420_colour_tiles(f.planes(), shift, offset, tiles, scratch);
                yuv420_to_bgr(f.planes(), bgr, scratch);
                const MarkerClassLut::ChromaBound bound{shift, offset};
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        if (tiles.at(x / ImageTiles::kSize, y / ImageTiles::kSize)) continue;
                        const std::uint8_t* p = bgr.ptr<std::uint8_t>(y) + 3 * x;
                        const int top = std::max({p[0], p[1], p[2]}), chroma = top - std::min({p[0], p[1], p[2]});
                        ASSERT_FALSE(bound.admits(top, chroma)) << "pixel " << x << ", " << y << " in an unflagged tile";
                        ++checked;
                    }
                flagged += std::count(tiles.flags.begin(), tiles.flags.end(), 1);
                total += static_cast<long>(tiles.flags.size());
            }
    EXPECT_GT(checked, 1000000);  // most pixels were in unflagged tiles: the test tested something
    std::printf("  %ld pixels of unflagged tiles checked; %.1f%% of tiles flagged\n", checked, 100.0 * flagged / total);
}

TEST(Yuv420ColourTiles, HoldsAtTheEdgeOfTheBound) {
    // Flat colour over the whole frame (so every tile's neighbours are alike and the colour
    // interpolates without rounding), each tile its own luma (every value 0..255): offsets from
    // neutral of 0..16 in the directions where the channel differences grow fastest. A bound
    // looser than the one promised lets some tile go unflagged with a pixel that passes.
    Yuv420Scratch scratch;
    cv::Mat bgr;
    ImageTiles tiles;
    const int w = 640, h = 480;
    Frame f{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h), {}, {}};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            f.y[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>((y / 16 * 40 + x / 16) * 7 % 256);
    long near_edge = 0;  // passing pixels within a level of the largest chroma an unflagged tile had
    for (int m = 0; m <= 16; ++m)
        for (const auto& [su, sv] : std::vector<std::pair<int, int>>{{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {-1, 1}, {1, -1}}) {
            f.u.assign(static_cast<std::size_t>(w / 2) * (h / 2), static_cast<std::uint8_t>(128 + su * m));
            f.v.assign(f.u.size(), static_cast<std::uint8_t>(128 + sv * m));
            yuv420_to_bgr(f.planes(), bgr, scratch);
            for (const auto& [shift, offset] : std::vector<std::pair<int, int>>{{2, 5}, {1, 0}, {0, 2}, {3, 20}, {8, 0}, {1, 9}}) {
                SCOPED_TRACE("offset " + std::to_string(su * m) + ", " + std::to_string(sv * m) + " bound >> " +
                             std::to_string(shift) + " + " + std::to_string(offset));
                yuv420_colour_tiles(f.planes(), shift, offset, tiles, scratch);
                const MarkerClassLut::ChromaBound bound{shift, offset};
                for (int y = 0; y < h; y += 16)
                    for (int x = 0; x < w; x += 16) {
                        const std::uint8_t* p = bgr.ptr<std::uint8_t>(y) + 3 * x;
                        const int top = std::max({p[0], p[1], p[2]}), chroma = top - std::min({p[0], p[1], p[2]});
                        if (tiles.at(x / 16, y / 16)) {
                            near_edge += !bound.admits(top, chroma) && bound.admits(top, chroma + 2);
                            continue;
                        }
                        ASSERT_FALSE(bound.admits(top, chroma)) << "tile at " << x << ", " << y << ": chroma " << chroma << ", top " << top;
                    }
            }
        }
    // The bound is close: many flagged tiles have pixels that miss the test by at most 2 levels.
    EXPECT_GT(near_edge, 1000);
}

TEST(Yuv420ColourTiles, ANeutralFrameFlagsNothingAndAColourSpotItsTiles) {
    std::mt19937 random(9);
    Yuv420Scratch scratch;
    ImageTiles tiles;
    Frame f = scene(640, 480, 90, 170, 2, 0, random);
    yuv420_colour_tiles(f.planes(), 2, 5, tiles, scratch);  // the default marker colours' bound
    EXPECT_EQ(std::count(tiles.flags.begin(), tiles.flags.end(), 1), 0);
    // A saturated spot of 2 x 2 colour samples at luma pixels 200..203, 100..103: its tile, and
    // no tile that its colour does not reach.
    for (int j = 50; j < 52; ++j)
        for (int i = 100; i < 102; ++i) f.u[static_cast<std::size_t>(j) * 320 + i] = 40;
    yuv420_colour_tiles(f.planes(), 2, 5, tiles, scratch);
    EXPECT_TRUE(tiles.at(200 / 16, 100 / 16));
    EXPECT_EQ(std::count(tiles.flags.begin(), tiles.flags.end(), 1), 1);
}

TEST(Yuv420ToBgrTiles, ConvertedTilesEqualTheWholeConversionAndNoOtherPixelChanges) {
    std::mt19937 random(3);
    Yuv420Scratch scratch;
    cv::Mat whole, tiled;
    ImageTiles tiles;
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{2, 2}, {18, 4}, {30, 18}, {34, 30}, {96, 64}, {322, 182}, {640, 480}})
        for (const double share : {0.0, 0.1, 0.5, 1.0}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(share) + " of tiles");
            const Frame f = scene(w, h, 0, 255, 127, 0, random);  // every byte random
            tiles.reset(w, h, 0, w % 4 ? 8 : 16);
            std::bernoulli_distribution pick(share);
            for (auto& t : tiles.flags) t = pick(random);
            yuv420_to_bgr(f.planes(), whole, scratch);
            tiled.create(h, w, CV_8UC3);
            tiled.setTo(cv::Scalar(7, 77, 177));
            yuv420_to_bgr_tiles(f.planes(), tiles, tiled, scratch);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const bool in = tiles.at(x / tiles.size, y / tiles.size);
                    const cv::Vec3b got = tiled.at<cv::Vec3b>(y, x), right = whole.at<cv::Vec3b>(y, x);
                    if (in) {
                        ASSERT_EQ(got, right) << "pixel " << x << ", " << y << " converted";
                        continue;
                    }
                    if (got == cv::Vec3b(7, 77, 177)) continue;  // left as it was
                    // Converted beside a flagged stretch (within 8 pixels of a flagged tile in its row): right.
                    bool beside = false;
                    for (int dx = -8; dx <= 8; ++dx)
                        beside |= x + dx >= 0 && x + dx < w && tiles.at((x + dx) / tiles.size, y / tiles.size);
                    ASSERT_TRUE(beside) << "pixel " << x << ", " << y << " changed far from a flagged tile";
                    ASSERT_EQ(got, right) << "pixel " << x << ", " << y << " converted beside";
                }
        }
}

TEST(ImageTiles, AroundFlagsEveryPixelWithinTheMarginOfAFlaggedTile) {
    std::mt19937 random(21);
    ImageTiles coarse, fine;
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{16, 16}, {40, 24}, {100, 70}, {322, 182}})
        for (const int margin : {0, 1, 4, 8, 10})
            for (const int fine_size : {8, 16}) {
                SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " margin " + std::to_string(margin) + " in " +
                             std::to_string(fine_size));
                coarse.reset(w, h);
                std::bernoulli_distribution pick(0.15);
                for (auto& t : coarse.flags) t = pick(random);
                coarse.around(w, h, margin, fine_size, fine);
                ASSERT_TRUE(fine.fits(w, h));
                // Whether pixel x, y is within d (chessboard) of a pixel of a flagged tile.
                const auto within = [&](int x, int y, int d) {
                    for (int r = 0; r < coarse.rows; ++r)
                        for (int c = 0; c < coarse.columns; ++c)
                            if (coarse.at(c, r)) {
                                const int dx = std::max({0, 16 * c - x, x - (16 * c + 15)});
                                const int dy = std::max({0, 16 * r - y, y - (16 * r + 15)});
                                if (std::max(dx, dy) <= d) return true;
                            }
                    return false;
                };
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const bool near = within(x, y, margin);
                        const bool in = fine.at(x / fine_size, y / fine_size);
                        if (near) {
                            ASSERT_TRUE(in) << "pixel " << x << ", " << y;
                        }
                        // Nothing farther than the margin rounded up to a whole fine tile.
                        if (!near && in) {
                            ASSERT_TRUE(within(x, y, margin + fine_size)) << "pixel " << x << ", " << y << " flagged far from any flagged tile";
                        }
                    }
            }
}
