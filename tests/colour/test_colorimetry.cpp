// The CIE observer data, RGB colour spaces, dominant wavelength and purity, each checked against
// published values or an independent computation written here.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "huecap/colour/cie1931.hpp"
#include "huecap/colour/dominant_wavelength.hpp"
#include "huecap/colour/pixel_colour.hpp"
#include "huecap/colour/rgb_colour_space.hpp"
#include "huecap/error.hpp"

using namespace huecap;

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Independent of the library's geometry: walk the locus at 0.01 nm and keep the wavelength
// whose direction from white is closest to `dir` (same side).
double brute_force_locus_wavelength(const Eigen::Vector2d& white, const Eigen::Vector2d& dir, Eigen::Vector2d* hit) {
    double best_nm = NAN, best_sin = 1e9;
    const Eigen::Vector2d u = dir.normalized();
    for (int i = 0; i <= 32000; ++i) {
        const double nm = 380.0 + 0.01 * i;
        const Eigen::Vector3d cmf = cie1931_cmf_at(nm);
        const Eigen::Vector2d p(cmf.x() / cmf.sum(), cmf.y() / cmf.sum());
        const Eigen::Vector2d d = (p - white).normalized();
        if (d.dot(u) <= 0) continue;
        const double s = std::abs(cross2(d, u));
        if (s < best_sin) {
            best_sin = s;
            best_nm = nm;
            if (hit) *hit = p;
        }
    }
    return best_nm;
}

// sRGB (IEC 61966-2-1) decoding and its published matrix, written out here on purpose.
Eigen::Vector3d srgb_to_xyz_reference(int r, int g, int b) {
    auto lin = [](int v) {
        const double c = v / 255.0;
        return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    };
    Eigen::Matrix3d m;
    m << 0.4124, 0.3576, 0.1805, 0.2126, 0.7152, 0.0722, 0.0193, 0.1192, 0.9505;
    return m * Eigen::Vector3d(lin(r), lin(g), lin(b));
}

}  // namespace

TEST(Cie1931, TableSumsMatchThePublishedSums) {
    // CIE 015: the 5 nm table sums to 21.371524, 21.371327, 21.371540 over 380-780 nm; a typo
    // in any row moves these.
    double sx = 0, sy = 0, sz = 0;
    for (const auto& s : cie1931_2deg_cmf()) {
        sx += s.x_bar;
        sy += s.y_bar;
        sz += s.z_bar;
    }
    EXPECT_NEAR(sx, 21.371524, 2e-6);
    EXPECT_NEAR(sy, 21.371327, 2e-6);
    EXPECT_NEAR(sz, 21.371540, 2e-6);
    EXPECT_DOUBLE_EQ(cie1931_2deg_cmf().front().wavelength_nm, 380.0);
    EXPECT_DOUBLE_EQ(cie1931_2deg_cmf().back().wavelength_nm, 780.0);
    for (size_t i = 1; i < cie1931_2deg_cmf().size(); ++i)
        EXPECT_DOUBLE_EQ(cie1931_2deg_cmf()[i].wavelength_nm - cie1931_2deg_cmf()[i - 1].wavelength_nm, 5.0);
    // The equal-energy spectrum is white E at (1/3, 1/3).
    EXPECT_NEAR(sx / (sx + sy + sz), 1.0 / 3, 1e-5);
    EXPECT_NEAR(sy / (sx + sy + sz), 1.0 / 3, 1e-5);
    EXPECT_DOUBLE_EQ(cie1931_cmf_at(555.0).y(), 1.0);  // luminous efficiency peaks at 555 nm
}

TEST(Cie1931, LocusChromaticitiesMatchTheCieTable) {
    // CIE 1931 chromaticity coordinates of the spectrum (CIE 015 table T.4, x and y columns).
    const struct {
        double nm, x, y;
    } expected[] = {{450, 0.15664, 0.01771}, {500, 0.00817, 0.53842}, {520, 0.07430, 0.83380},
                    {550, 0.30160, 0.69231}, {600, 0.62704, 0.37249}, {700, 0.73469, 0.26531}};
    const SpectralLocus locus;
    for (const auto& e : expected) {
        const Eigen::Vector2d p = locus.at(e.nm);
        EXPECT_NEAR(p.x(), e.x, 1e-5) << e.nm;
        EXPECT_NEAR(p.y(), e.y, 1e-5) << e.nm;
    }
}

TEST(RgbColourSpace, SrgbMatrixMatchesIec61966) {
    const Eigen::Matrix3d m = rgb_to_xyz_matrix(srgb_primaries());
    Eigen::Matrix3d published;
    published << 0.4124, 0.3576, 0.1805, 0.2126, 0.7152, 0.0722, 0.0193, 0.1192, 0.9505;
    EXPECT_LT((m - published).cwiseAbs().maxCoeff(), 2e-4) << m;
}

TEST(RgbColourSpace, EveryTable3SystemMapsWhiteAndPrimariesToTheirChromaticities) {
    for (const RgbPrimaries& p : known_primaries()) {
        const Eigen::Matrix3d m = rgb_to_xyz_matrix(p);
        const Eigen::Vector3d white = m * Eigen::Vector3d::Ones();
        EXPECT_NEAR(white.y(), 1.0, 1e-12) << p.name;
        EXPECT_LT((xyz_to_xy(white) - p.white).norm(), 1e-12) << p.name;
        EXPECT_LT((xyz_to_xy(m.col(0)) - p.red).norm(), 1e-12) << p.name;
        EXPECT_LT((xyz_to_xy(m.col(1)) - p.green).norm(), 1e-12) << p.name;
        EXPECT_LT((xyz_to_xy(m.col(2)) - p.blue).norm(), 1e-12) << p.name;
    }
    EXPECT_DOUBLE_EQ(ntsc_primaries().white.x(), 0.3101);  // the paper's Table 3
    EXPECT_DOUBLE_EQ(smpte_primaries().green.y(), 0.595);
    EXPECT_EQ(primaries_by_name("ebu").name, "ebu");
    EXPECT_THROW(primaries_by_name("adobe"), Error);
    EXPECT_THROW(transfer_by_name("gamma"), Error);
}

TEST(RgbColourSpace, TransferFunctionsRoundTrip) {
    for (double v = 0.0; v <= 1.0; v += 0.01) {
        EXPECT_NEAR(encode_transfer(Transfer::srgb, decode_transfer(Transfer::srgb, v)), v, 1e-12);
        EXPECT_DOUBLE_EQ(decode_transfer(Transfer::linear, v), v);
    }
    EXPECT_NEAR(decode_transfer(Transfer::srgb, 0.5), 0.214041, 1e-6);  // sRGB mid-grey
}

TEST(DominantWavelength, LocusPointsMapBackToTheirWavelength) {
    const SpectralLocus locus;
    for (const RgbPrimaries& p : known_primaries()) {
        const DominantWavelengthFinder finder(locus, p.white);
        for (double nm = 400.0; nm <= 700.0; nm += 0.37) {
            const Eigen::Vector2d on_locus = locus.at(nm);
            for (double f : {1.0, 0.5, 0.05}) {  // on the locus and towards white
                const DominantWavelength d = finder.find(p.white + f * (on_locus - p.white));
                ASSERT_TRUE(d.has_hue()) << nm;
                EXPECT_FALSE(d.complementary) << nm;
                EXPECT_NEAR(d.wavelength_nm, nm, 0.5) << p.name << " at purity " << f;
                EXPECT_NEAR(d.purity, f, 1e-3) << p.name << " " << nm;
            }
        }
    }
}

TEST(DominantWavelength, WhiteAndGreysHaveNoHue) {
    const SpectralLocus locus;
    for (const RgbPrimaries& p : known_primaries()) {
        const DominantWavelengthFinder finder(locus, p.white);
        const DominantWavelength d = finder.find(p.white);
        EXPECT_FALSE(d.has_hue()) << p.name;
        EXPECT_EQ(d.purity, 0.0);
        const PixelColourAnalyser analyser(ColourModel{p, Transfer::srgb});
        for (int g = 0; g < 256; ++g) {
            const PixelColour c = analyser.analyse(g, g, g);
            EXPECT_FALSE(c.hue.has_hue()) << p.name << " grey " << g;
            EXPECT_LT(c.hue.purity, 1e-9);
        }
    }
}

TEST(DominantWavelength, PurplesGiveAComplementaryWavelength) {
    const SpectralLocus locus;
    const Eigen::Vector2d white = srgb_primaries().white;
    const DominantWavelengthFinder finder(locus, white);
    const Eigen::Vector2d violet = locus.at(380.0), red = locus.at(700.0);
    for (double s = 0.05; s < 1.0; s += 0.05) {
        const Eigen::Vector2d on_purple_line = violet + s * (red - violet);
        for (double f : {1.0, 0.3}) {
            const Eigen::Vector2d c = white + f * (on_purple_line - white);
            const DominantWavelength d = finder.find(c);
            ASSERT_TRUE(d.has_hue());
            EXPECT_TRUE(d.complementary);
            EXPECT_NEAR(d.purity, f, 1e-9);
            EXPECT_LT(d.signed_wavelength_nm(), 0.0);
            // The opposite ray, searched independently, meets the locus at the same place.
            EXPECT_NEAR(d.wavelength_nm, brute_force_locus_wavelength(white, white - c, nullptr), 0.05) << s;
        }
    }
}

TEST(DominantWavelength, SrgbColoursAgreeWithABruteForceSearch) {
    const PixelColourAnalyser analyser;  // sRGB primaries and transfer, D65
    const Eigen::Vector2d white(0.3127, 0.3290);
    const struct {
        const char* name;
        int r, g, b;
        double lo, hi;  // where the literature puts it (nm; complementary for magenta)
        bool purple;
    } colours[] = {{"red", 255, 0, 0, 610, 613, false},     {"green", 0, 255, 0, 548, 551, false},
                   {"blue", 0, 0, 255, 463, 466, false},    {"yellow", 255, 255, 0, 569, 572, false},
                   {"cyan", 0, 255, 255, 490, 493, false},  {"magenta", 255, 0, 255, 547, 551, true},
                   {"orange", 255, 128, 0, 589, 593, false}};
    for (const auto& c : colours) {
        const PixelColour got = analyser.analyse(c.r, c.g, c.b);
        const Eigen::Vector3d xyz = srgb_to_xyz_reference(c.r, c.g, c.b);
        const Eigen::Vector2d xy(xyz.x() / xyz.sum(), xyz.y() / xyz.sum());
        EXPECT_NEAR(got.luminance, xyz.y(), 2e-4) << c.name;
        Eigen::Vector2d hit = Eigen::Vector2d::Zero();
        double expected_nm, expected_purity;
        if (!c.purple) {
            expected_nm = brute_force_locus_wavelength(white, xy - white, &hit);
            expected_purity = (xy - white).norm() / (hit - white).norm();
        } else {
            expected_nm = brute_force_locus_wavelength(white, white - xy, nullptr);
            // Purity against the line of purples (380 nm to 700 nm), intersected here.
            const Eigen::Vector3d a3 = cie1931_cmf_at(380), b3 = cie1931_cmf_at(700);
            const Eigen::Vector2d a(a3.x() / a3.sum(), a3.y() / a3.sum()), b(b3.x() / b3.sum(), b3.y() / b3.sum());
            const Eigen::Vector2d d = xy - white, e = b - a;
            const double t = cross2(a - white, e) / cross2(d, e);
            expected_purity = 1.0 / t;
        }
        EXPECT_EQ(got.hue.complementary, c.purple) << c.name;
        EXPECT_NEAR(got.hue.wavelength_nm, expected_nm, 0.1) << c.name;
        EXPECT_NEAR(got.hue.purity, expected_purity, 2e-3) << c.name;
        EXPECT_GE(got.hue.wavelength_nm, c.lo) << c.name;
        EXPECT_LE(got.hue.wavelength_nm, c.hi) << c.name;
        std::printf("  %-8s (%3d,%3d,%3d): %s%.2f nm, purity %.3f, Y %.4f\n", c.name, c.r, c.g, c.b,
                    c.purple ? "complementary " : "", got.hue.wavelength_nm, got.hue.purity, got.luminance);
    }
}

TEST(DominantWavelength, LinearTransferIsThePapersRgbOver255) {
    const PixelColourAnalyser paper(ColourModel{ntsc_primaries(), Transfer::linear});
    const Eigen::Matrix3d m = rgb_to_xyz_matrix(ntsc_primaries());
    const Eigen::Vector3d expected = m * Eigen::Vector3d(200, 100, 50) / 255.0;
    EXPECT_LT((paper.to_xyz(200, 100, 50) - expected).norm(), 1e-12);
}
