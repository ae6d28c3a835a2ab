#include "huecap/colour/rgb_colour_space.hpp"

#include <Eigen/LU>

#include <cmath>

#include "huecap/colour/cie1931.hpp"
#include "huecap/error.hpp"

namespace huecap {

RgbPrimaries ntsc_primaries() { return {"ntsc", {0.67, 0.33}, {0.21, 0.71}, {0.14, 0.08}, {0.3101, 0.3162}}; }
RgbPrimaries ebu_primaries() { return {"ebu", {0.64, 0.33}, {0.29, 0.60}, {0.15, 0.06}, {0.3127, 0.3291}}; }
RgbPrimaries smpte_primaries() { return {"smpte", {0.630, 0.340}, {0.310, 0.595}, {0.155, 0.070}, {0.3127, 0.3291}}; }
RgbPrimaries srgb_primaries() { return {"srgb", {0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}, {0.3127, 0.3290}}; }

std::vector<RgbPrimaries> known_primaries() {
    return {srgb_primaries(), ntsc_primaries(), ebu_primaries(), smpte_primaries()};
}

RgbPrimaries primaries_by_name(const std::string& name) {
    if (name == "rec709") return srgb_primaries();
    for (auto& p : known_primaries())
        if (p.name == name) return p;
    throw Error("unknown RGB primaries '" + name + "': expected srgb, rec709, ntsc, ebu or smpte");
}

Transfer transfer_by_name(const std::string& name) {
    if (name == "linear") return Transfer::linear;
    if (name == "srgb") return Transfer::srgb;
    throw Error("unknown transfer function '" + name + "': expected linear or srgb");
}

double decode_transfer(Transfer transfer, double v) {
    if (transfer == Transfer::linear) return v;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double encode_transfer(Transfer transfer, double v) {
    if (transfer == Transfer::linear) return v;
    return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

Eigen::Matrix3d rgb_to_xyz_matrix(const RgbPrimaries& p) {
    Eigen::Matrix3d columns;
    columns.col(0) = xy_to_xyz(p.red);
    columns.col(1) = xy_to_xyz(p.green);
    columns.col(2) = xy_to_xyz(p.blue);
    const Eigen::Vector3d scale = columns.inverse() * xy_to_xyz(p.white);
    return columns * scale.asDiagonal();
}

std::string ColourModel::describe() const {
    return primaries.name + " primaries, " + (transfer == Transfer::srgb ? "srgb" : "linear") + " transfer";
}

}  // namespace huecap
