// The lookup table gives, for every one of the 2^24 RGB triples, exactly what the direct
// computation gives.
#include <gtest/gtest.h>

#include <algorithm>

#include "huecap/colour/marker_class_lut.hpp"
#include "huecap/error.hpp"

using namespace huecap;

namespace {

std::vector<MarkerColourClass> test_classes() {
    // Deliberately not the shipped set: narrow and wide windows, a purple class, varied floors.
    return {{"red", 600, 700, false, 0.5, 0.004, {220, 20, 20}},
            {"yellow", 564, 579, false, 0.5, 0.01, {235, 210, 0}},
            {"green", 525, 560, false, 0.35, 0.004, {20, 190, 40}},
            {"cyan", 483, 502, false, 0.2, 0.02, {0, 200, 220}},
            {"blue", 450, 471, false, 0.4, 0.004, {20, 50, 230}},
            {"magenta", 535, 560, true, 0.35, 0.004, {210, 0, 210}}};
}

}  // namespace

TEST(MarkerClassLut, AgreesWithDirectComputationForEveryTriple) {
    for (const ColourModel& model : {ColourModel{}, ColourModel{ntsc_primaries(), Transfer::linear}}) {
        const auto classes = test_classes();
        const MarkerClassLut lut(classes, model, /*with_wavelength_codes=*/true);
        const PixelColourAnalyser analyser(model);
        double purity_floor = 1, luminance_floor = 1;
        for (const auto& c : classes) {
            purity_floor = std::min(purity_floor, c.min_purity);
            luminance_floor = std::min(luminance_floor, c.min_luminance);
        }
        long mismatched_classes = 0, mismatched_codes = 0, marker_entries = 0, below_chroma = 0, below_bound = 0;
        for (int r = 0; r < 256; ++r)
            for (int g = 0; g < 256; ++g)
                for (int b = 0; b < 256; ++b) {
                    const PixelColour c = analyser.analyse(r, g, b);
                    const int k = marker_class_of(classes, c);
                    const std::uint8_t expected = k < 0 ? MarkerClassLut::kNoClass : static_cast<std::uint8_t>(k);
                    const std::uint8_t got = lut.class_of(r, g, b);
                    mismatched_classes += got != expected;
                    mismatched_classes += lut.fast_class_of(r, g, b) != expected;
                    // Coded: accepted by a class, or a saturated hue whose bin no class claims.
                    const bool saturated = c.hue.purity >= purity_floor && c.luminance >= luminance_floor;
                    const std::uint8_t raw = MarkerClassLut::code_of(c.hue);
                    const bool hue_seen = k >= 0 || (saturated && lut.class_of_code(raw) == MarkerClassLut::kNoClass);
                    const std::uint8_t code = hue_seen ? raw : MarkerClassLut::kNoWavelength;
                    mismatched_codes += lut.wavelength_code(r, g, b) != code;
                    const int top = std::max({r, g, b}), chroma = top - std::min({r, g, b});
                    if (k >= 0) {
                        ++marker_entries;
                        below_chroma += chroma < lut.min_marker_chroma();
                        below_bound += !lut.marker_chroma_bound().admits(top, chroma);
                    }
                    if (code != MarkerClassLut::kNoWavelength) below_bound += !lut.code_chroma_bound().admits(top, chroma);
                }
        EXPECT_EQ(mismatched_classes, 0) << model.describe();
        EXPECT_EQ(mismatched_codes, 0) << model.describe();
        EXPECT_EQ(below_chroma, 0) << "the skip bound must never hide a marker pixel";
        EXPECT_EQ(below_bound, 0) << "the brightness-dependent skip bound must never hide a marker pixel";
        EXPECT_GT(marker_entries, 100000);
        EXPECT_GT(lut.min_marker_chroma(), 0);
        std::printf("  %s: %ld marker triples, skip bound chroma %d (codes %d), >= max/2^%d + %d\n",
                    model.describe().c_str(), marker_entries, lut.min_marker_chroma(), lut.min_code_chroma(),
                    lut.marker_chroma_bound().shift, lut.marker_chroma_bound().offset);
    }
}

TEST(MarkerClassLut, WavelengthCodesRoundTripTheirBins) {
    for (int code = 1; code <= MarkerClassLut::kDominantCodes + MarkerClassLut::kComplementaryCodes; ++code) {
        bool complementary = false;
        const double nm = MarkerClassLut::code_centre_nm(static_cast<std::uint8_t>(code), complementary);
        DominantWavelength d;
        d.wavelength_nm = nm;
        d.complementary = complementary;
        EXPECT_EQ(MarkerClassLut::code_of(d), code);
    }
    EXPECT_EQ(MarkerClassLut::code_of(DominantWavelength{}), MarkerClassLut::kNoWavelength);
}

TEST(MarkerClassLut, RejectsOverlappingWindows) {
    auto classes = test_classes();
    classes[1].min_nm = 590;  // yellow now overlaps red
    EXPECT_THROW(MarkerClassLut(classes, ColourModel{}), Error);
    classes = test_classes();
    classes[0].min_purity = 1.5;
    EXPECT_THROW(MarkerClassLut(classes, ColourModel{}), Error);
}
