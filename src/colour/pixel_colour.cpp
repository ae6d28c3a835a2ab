#include "huecap/colour/pixel_colour.hpp"

#include "huecap/colour/cie1931.hpp"

namespace huecap {

PixelColourAnalyser::PixelColourAnalyser(const ColourModel& model, const SpectralLocus& locus)
    : model_(model), rgb_to_xyz_(model.rgb_to_xyz()), finder_(locus, model.primaries.white) {
    for (int v = 0; v < 256; ++v) decode_[v] = decode_transfer(model.transfer, v / 255.0);
}

Eigen::Vector3d PixelColourAnalyser::to_xyz(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    return rgb_to_xyz_ * Eigen::Vector3d(decode_[r], decode_[g], decode_[b]);
}

PixelColour PixelColourAnalyser::analyse(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    PixelColour out;
    const Eigen::Vector3d xyz = to_xyz(r, g, b);
    out.luminance = xyz.y();
    if (!(xyz.sum() > 0.0)) return out;  // black: no hue
    out.xy = xyz_to_xy(xyz);
    // Greys land exactly on the white point, but rounding in the matrix leaves ~1e-16: snap.
    if (r == g && g == b) return out;
    out.hue = finder_.find(out.xy);
    return out;
}

}  // namespace huecap
