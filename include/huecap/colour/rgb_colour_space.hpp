#pragma once
// RGB colour spaces: primaries and white point (the paper's Table 3 plus sRGB/Rec.709), the
// RGB -> XYZ matrix derived from them (eq. 3), and the transfer function that turns 8-bit camera
// values into linear light.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace huecap {

struct RgbPrimaries {
    std::string name;
    Eigen::Vector2d red, green, blue, white;  // CIE 1931 xy
};

RgbPrimaries ntsc_primaries();   // NTSC 1953, white C (0.3101, 0.3162)
RgbPrimaries ebu_primaries();    // EBU (PAL/SECAM), white D65
RgbPrimaries smpte_primaries();  // SMPTE C, white D65
RgbPrimaries srgb_primaries();   // sRGB / Rec.709, white D65: the default for today's cameras
std::vector<RgbPrimaries> known_primaries();
// "ntsc", "ebu", "smpte", "srgb" (also "rec709"); throws huecap::Error naming the choices.
RgbPrimaries primaries_by_name(const std::string& name);

// How stored values relate to light: `linear` is the paper's (RGB / 255 used as is), `srgb` the
// IEC 61966-2-1 curve most cameras and renderers encode with.
enum class Transfer { linear, srgb };
Transfer transfer_by_name(const std::string& name);  // "linear" or "srgb"
double decode_transfer(Transfer transfer, double encoded);  // 0..1 -> linear 0..1
double encode_transfer(Transfer transfer, double linear);

// The standard derivation: columns are the primaries' XYZ scaled so that RGB (1, 1, 1) gives
// the white point with Y = 1.
Eigen::Matrix3d rgb_to_xyz_matrix(const RgbPrimaries& primaries);

// Everything needed to turn an 8-bit RGB triple into CIE XYZ.
struct ColourModel {
    RgbPrimaries primaries = srgb_primaries();
    Transfer transfer = Transfer::srgb;

    Eigen::Matrix3d rgb_to_xyz() const { return rgb_to_xyz_matrix(primaries); }
    std::string describe() const;  // e.g. "srgb primaries, srgb transfer"
};

}  // namespace huecap
