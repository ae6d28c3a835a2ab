#pragma once
// Dominant wavelength and excitation purity (the paper's section 3, eq. 4): the ray from the
// white point W through a colour C meets the spectral locus at the dominant wavelength. Where it
// meets the line of purples instead (the paper's "non-convertible region"), the colour is a
// purple: it has no dominant wavelength, and the opposite ray gives its complementary wavelength.
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace huecap {

struct DominantWavelength {
    // Dominant wavelength, or the complementary wavelength when `complementary` is set;
    // NaN when the colour is the white point itself (greys have no hue).
    double wavelength_nm = std::numeric_limits<double>::quiet_NaN();
    bool complementary = false;
    // Excitation purity |C - W| / |P - W|, P the locus (or purple-line) point on the ray:
    // 0 for white, 1 on the locus.
    double purity = 0.0;

    bool has_hue() const { return wavelength_nm == wavelength_nm; }
    // The CIE notation: complementary wavelengths are written negative.
    double signed_wavelength_nm() const { return complementary ? -wavelength_nm : wavelength_nm; }
};

// The spectral locus of the CIE 1931 observer, sampled finely (the colour-matching functions
// interpolated linearly between table rows), from 380 nm to `last_nm`. The locus is cut at 700 nm
// by default: beyond it the chromaticity stays at (0.7347, 0.2653) to four decimals, so a
// wavelength there cannot be told apart; the line of purples joins the two ends.
class SpectralLocus {
public:
    explicit SpectralLocus(double step_nm = 0.1, double first_nm = 380.0, double last_nm = 700.0);

    Eigen::Vector2d at(double wavelength_nm) const;  // chromaticity of a monochromatic light
    double first_nm() const { return first_nm_; }
    double last_nm() const { return last_nm_; }
    double step_nm() const { return step_nm_; }
    const std::vector<Eigen::Vector2d>& points() const { return points_; }

private:
    double first_nm_, last_nm_, step_nm_;
    std::vector<Eigen::Vector2d> points_;
};

// Finds dominant wavelengths around one white point. Built once (it sorts the locus by angle
// around the white point), then each query is a binary search plus one segment intersection.
class DominantWavelengthFinder {
public:
    DominantWavelengthFinder(const SpectralLocus& locus, const Eigen::Vector2d& white_xy);

    DominantWavelength find(const Eigen::Vector2d& colour_xy) const;
    const Eigen::Vector2d& white() const { return white_; }

private:
    // Locus wavelength and distance from white along direction `dir` (|dir| arbitrary); false
    // when the ray leaves through the line of purples.
    bool hit_locus(const Eigen::Vector2d& dir, double& wavelength_nm, double& t) const;
    double hit_purple_line(const Eigen::Vector2d& dir) const;  // ray parameter t

    Eigen::Vector2d white_;
    std::vector<Eigen::Vector2d> points_;
    std::vector<double> angle_;  // unwrapped, strictly decreasing with wavelength
    std::vector<double> wavelengths_;
    std::vector<std::uint32_t> bucket_first_;  // per angle bucket: first point at or below its top
    double bucket_scale_ = 0.0;
    double first_nm_, step_nm_;
};

}  // namespace huecap
