// 4:2:0 frames to BGR: every pixel within one level of a double-precision evaluation of the same
// interpolation and BT.601 matrix, on random planes of many sizes (the 16-pixel vector path, its
// tail, strides wider than the rows), flat colours back to the RGB they were made from, and a
// colour edge interpolated (no 2 x 2 steps).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "huecap/error.hpp"
#include "huecap/stereo/yuv420_to_bgr.hpp"

using namespace huecap;

namespace {

struct Frame {
    int width, height, y_stride, uv_stride;
    std::vector<std::uint8_t> y, u, v;
    Yuv420Planes planes() const { return {y.data(), u.data(), v.data(), y_stride, uv_stride, width, height}; }
};

Frame random_frame(int width, int height, int padding, std::mt19937& random) {
    Frame f{width, height, width + padding, width / 2 + padding, {}, {}, {}};
    f.y.resize(static_cast<std::size_t>(f.y_stride) * height);
    f.u.resize(static_cast<std::size_t>(f.uv_stride) * height / 2);
    f.v.resize(f.u.size());
    for (auto* plane : {&f.y, &f.u, &f.v})
        for (auto& b : *plane) b = static_cast<std::uint8_t>(random());
    return f;
}

// The colour plane at full resolution: samples between two columns and two rows, bilinear,
// edges repeated.
double chroma_at(const std::vector<std::uint8_t>& plane, int stride, int half_w, int half_h, int x, int y) {
    const double cx = std::clamp((x - 0.5) / 2.0, 0.0, half_w - 1.0), cy = std::clamp((y - 0.5) / 2.0, 0.0, half_h - 1.0);
    const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
    const int x1 = std::min(x0 + 1, half_w - 1), y1 = std::min(y0 + 1, half_h - 1);
    const double fx = cx - x0, fy = cy - y0;
    const auto at = [&](int i, int j) { return double(plane[static_cast<std::size_t>(j) * stride + i]); };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

std::array<double, 3> reference_bgr(const Frame& f, int x, int y) {
    const double luma = 1.164383 * (std::max(0, f.y[static_cast<std::size_t>(y) * f.y_stride + x] - 16));
    const double u = chroma_at(f.u, f.uv_stride, f.width / 2, f.height / 2, x, y) - 128;
    const double v = chroma_at(f.v, f.uv_stride, f.width / 2, f.height / 2, x, y) - 128;
    const auto c = [](double value) { return std::clamp(value, 0.0, 255.0); };
    return {c(luma + 2.017232 * u), c(luma - 0.391762 * u - 0.812968 * v), c(luma + 1.596027 * v)};
}

}  // namespace

TEST(Yuv420ToBgr, MatchesTheInterpolationAndMatrixEverywhere) {
    std::mt19937 random(11);
    Yuv420Scratch scratch;
    cv::Mat bgr;
    for (const auto& [w, h, padding] : std::vector<std::array<int, 3>>{
             {2, 2, 0}, {4, 2, 3}, {18, 4, 0}, {30, 6, 5}, {32, 8, 0}, {34, 10, 16}, {320, 240, 0}, {322, 182, 7}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " padding " + std::to_string(padding));
        const Frame f = random_frame(w, h, padding, random);
        yuv420_to_bgr(f.planes(), bgr, scratch);
        ASSERT_EQ(bgr.cols, w);
        ASSERT_EQ(bgr.rows, h);
        ASSERT_EQ(bgr.type(), CV_8UC3);
        double worst = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const auto expected = reference_bgr(f, x, y);
                const auto* p = bgr.ptr<std::uint8_t>(y) + 3 * x;
                for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(p[c] - expected[c]));
            }
        EXPECT_LE(worst, 1.0);
    }
}

TEST(Yuv420ToBgr, FlatColoursComeBackAsTheirRgb) {
    Yuv420Scratch scratch;
    cv::Mat bgr;
    for (const auto& rgb : std::vector<std::array<int, 3>>{{0, 0, 0}, {255, 255, 255}, {200, 30, 40}, {20, 180, 60}, {30, 60, 220}, {128, 128, 128}}) {
        // BT.601 video range, RGB -> YUV.
        const double r = rgb[0], g = rgb[1], b = rgb[2];
        const double Y = 16 + 0.256788 * r + 0.504129 * g + 0.097906 * b;
        const double U = 128 - 0.148223 * r - 0.290993 * g + 0.439216 * b;
        const double V = 128 + 0.439216 * r - 0.367788 * g - 0.071427 * b;
        Frame f{48, 4, 48, 24, std::vector<std::uint8_t>(48 * 4, static_cast<std::uint8_t>(std::lround(Y))),
                std::vector<std::uint8_t>(24 * 2, static_cast<std::uint8_t>(std::lround(U))),
                std::vector<std::uint8_t>(24 * 2, static_cast<std::uint8_t>(std::lround(V)))};
        yuv420_to_bgr(f.planes(), bgr, scratch);
        for (int x = 0; x < 48; ++x) {
            const auto* p = bgr.ptr<std::uint8_t>(2) + 3 * x;
            EXPECT_NEAR(p[2], r, 2.0) << x;
            EXPECT_NEAR(p[1], g, 2.0) << x;
            EXPECT_NEAR(p[0], b, 2.0) << x;
        }
    }
}

TEST(Yuv420ToBgr, AColourEdgeIsInterpolatedNotStepped) {
    // Red on the left half of the colour samples, neutral on the right: at full resolution the
    // red fades over the columns around the edge instead of jumping between pixel pairs.
    Frame f{64, 4, 64, 32, std::vector<std::uint8_t>(64 * 4, 120), std::vector<std::uint8_t>(32 * 2, 128),
            std::vector<std::uint8_t>(32 * 2, 128)};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 16; ++i) f.v[j * 32 + i] = 220;
    Yuv420Scratch scratch;
    cv::Mat bgr;
    yuv420_to_bgr(f.planes(), bgr, scratch);
    const auto red = [&](int x) { return int(bgr.ptr<std::uint8_t>(1)[3 * x + 2]); };
    EXPECT_GT(red(30), red(31));
    EXPECT_GT(red(31), red(32));
    EXPECT_GT(red(32), red(33));
    EXPECT_EQ(red(0), red(29));
    EXPECT_EQ(red(34), red(63));
}

TEST(Yuv420ToBgr, RefusesOddSizes) {
    Frame f{3, 2, 3, 1, std::vector<std::uint8_t>(6), std::vector<std::uint8_t>(1), std::vector<std::uint8_t>(1)};
    Yuv420Scratch scratch;
    cv::Mat bgr;
    EXPECT_THROW(yuv420_to_bgr(f.planes(), bgr, scratch), Error);
}
