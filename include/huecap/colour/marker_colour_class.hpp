#pragma once
// A marker colour class: which hues, how saturated and how bright a pixel must be to belong to
// markers of that colour. Purples (magenta) are given by a window of complementary wavelengths.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "huecap/colour/pixel_colour.hpp"

namespace huecap {

struct MarkerColourClass {
    std::string name;
    double min_nm = 0.0, max_nm = 0.0;  // wavelength window, inclusive
    bool complementary = false;         // the window is of complementary wavelengths (purples)
    double min_purity = 0.0;            // excitation purity, 0..1
    double min_luminance = 0.0;         // CIE Y, 0..1
    std::array<std::uint8_t, 3> display_srgb{0, 0, 0};  // R, G, B a renderer paints the marker with

    bool accepts(const PixelColour& c) const;
};

// Index of the first class that accepts the colour, or -1.
int marker_class_of(const std::vector<MarkerColourClass>& classes, const PixelColour& colour);

// Throws huecap::Error when a class is malformed or two windows overlap.
void validate_marker_colours(const std::vector<MarkerColourClass>& classes);

}  // namespace huecap
