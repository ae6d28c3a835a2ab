#pragma once
// From an 8-bit RGB triple to what a marker class is judged by: dominant (or complementary)
// wavelength, excitation purity and luminance, in one colour model.
#include <array>
#include <cstdint>

#include "huecap/colour/dominant_wavelength.hpp"
#include "huecap/colour/rgb_colour_space.hpp"

namespace huecap {

struct PixelColour {
    DominantWavelength hue;
    double luminance = 0.0;  // CIE Y, 0..1 (white = 1)
    Eigen::Vector2d xy{0.0, 0.0};
};

class PixelColourAnalyser {
public:
    explicit PixelColourAnalyser(const ColourModel& model = {}, const SpectralLocus& locus = SpectralLocus());

    PixelColour analyse(std::uint8_t r, std::uint8_t g, std::uint8_t b) const;
    Eigen::Vector3d to_xyz(std::uint8_t r, std::uint8_t g, std::uint8_t b) const;
    const ColourModel& model() const { return model_; }
    const DominantWavelengthFinder& finder() const { return finder_; }

private:
    ColourModel model_;
    Eigen::Matrix3d rgb_to_xyz_;
    std::array<double, 256> decode_{};
    DominantWavelengthFinder finder_;
};

}  // namespace huecap
