#pragma once
// The CIE 1931 2-degree standard colorimetric observer: the colour-matching functions x̄, ȳ, z̄
// the paper's eq. 1 integrates against, tabulated every 5 nm from 380 to 780 nm.
#include <Eigen/Core>

#include <array>

namespace huecap {

struct CmfSample {
    double wavelength_nm;
    double x_bar, y_bar, z_bar;
};

inline constexpr double kCmfFirstNm = 380.0;
inline constexpr double kCmfLastNm = 780.0;
inline constexpr double kCmfStepNm = 5.0;
inline constexpr int kCmfSamples = 81;

// The table (CIE 015:2004, table T.4; as distributed by CVRL, file ciexyz31).
const std::array<CmfSample, kCmfSamples>& cie1931_2deg_cmf();

// x̄, ȳ, z̄ at any wavelength in [380, 780] nm, linearly interpolated between table rows;
// zero outside.
Eigen::Vector3d cie1931_cmf_at(double wavelength_nm);

// Chromaticity (eq. 2): x = X / (X + Y + Z), y = Y / (X + Y + Z). NaN for black.
Eigen::Vector2d xyz_to_xy(const Eigen::Vector3d& xyz);
// XYZ of chromaticity xy at luminance Y.
Eigen::Vector3d xy_to_xyz(const Eigen::Vector2d& xy, double luminance = 1.0);

}  // namespace huecap
