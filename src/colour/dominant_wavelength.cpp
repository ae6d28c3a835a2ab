#include "huecap/colour/dominant_wavelength.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/colour/cie1931.hpp"
#include "huecap/error.hpp"

namespace huecap {
namespace {

constexpr double kGreyEpsilon = 1e-9;  // |C - W| below this: the colour is white

// An angle-like measure in [0, 4) for a full turn that grows monotonically with the true angle
// (counter-clockwise from +x): sorting and bisecting by it picks the same locus segment as
// atan2 would, at a fraction of the cost (the segment is then intersected exactly).
constexpr double kTurn = 4.0;
double pseudo_angle(double x, double y) {
    const double s = std::abs(x) + std::abs(y);
    if (s == 0.0) return 0.0;
    if (y >= 0) return x >= 0 ? y / s : 1.0 - x / s;
    return x < 0 ? 2.0 - y / s : 3.0 + x / s;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Ray W + t dir against segment a-b: t and s (position along a-b); false when they miss.
bool ray_segment(const Eigen::Vector2d& w, const Eigen::Vector2d& dir, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, double& t, double& s) {
    const Eigen::Vector2d e = b - a;
    const double den = cross(dir, e);
    if (std::abs(den) < 1e-300) return false;
    const Eigen::Vector2d wa = a - w;
    t = cross(wa, e) / den;
    s = cross(wa, dir) / den;
    return t > 0.0;
}

}  // namespace

SpectralLocus::SpectralLocus(double step_nm, double first_nm, double last_nm)
    : first_nm_(first_nm), last_nm_(last_nm), step_nm_(step_nm) {
    if (!(step_nm > 0) || first_nm < kCmfFirstNm || last_nm > kCmfLastNm || last_nm <= first_nm)
        throw Error("spectral locus: bad wavelength range");
    const int n = static_cast<int>(std::lround((last_nm - first_nm) / step_nm)) + 1;
    points_.reserve(n);
    for (int i = 0; i < n; ++i) points_.push_back(at(first_nm + i * step_nm));
}

Eigen::Vector2d SpectralLocus::at(double wavelength_nm) const { return xyz_to_xy(cie1931_cmf_at(wavelength_nm)); }

DominantWavelengthFinder::DominantWavelengthFinder(const SpectralLocus& locus, const Eigen::Vector2d& white_xy)
    : white_(white_xy), first_nm_(locus.first_nm()), step_nm_(locus.step_nm()) {
    // Seen from the white point the locus turns clockwise as the wavelength grows. Keep the
    // points whose angle keeps decreasing: at the violet end the tabulated chromaticities wobble
    // by 1e-4 and would fold the curve back on itself.
    const auto& pts = locus.points();
    double previous = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector2d d = pts[i] - white_;
        double a = pseudo_angle(d.x(), d.y());  // the violet end lies below-left of white: near 2.7
        if (i > 0) {
            while (a > previous + kTurn / 2) a -= kTurn;
            while (a < previous - kTurn / 2) a += kTurn;
            if (!(a < previous)) continue;
        }
        points_.push_back(pts[i]);
        angle_.push_back(a);
        wavelengths_.push_back(first_nm_ + static_cast<double>(i) * step_nm_);
        previous = a;
    }
    if (angle_.front() - angle_.back() >= kTurn) throw Error("dominant wavelength: white point outside the locus");
    // Buckets over the locus's angles so that a query starts next to its segment.
    constexpr int kBuckets = 8192;
    const double lo = angle_.back(), hi = angle_.front();
    bucket_scale_ = kBuckets / (hi - lo);
    bucket_first_.resize(kBuckets);
    for (int k = 0; k < kBuckets; ++k) {
        const double top = lo + (k + 1) / bucket_scale_;
        const auto it = std::lower_bound(angle_.begin(), angle_.end(), top, [](double v, double x) { return v > x; });
        bucket_first_[k] = static_cast<std::uint32_t>(it - angle_.begin());
    }
}

bool DominantWavelengthFinder::hit_locus(const Eigen::Vector2d& dir, double& wavelength_nm, double& t) const {
    double a = pseudo_angle(dir.x(), dir.y());
    const double lo = angle_.back(), hi = angle_.front();
    while (a < lo) a += kTurn;
    while (a >= lo + kTurn) a -= kTurn;
    if (a > hi) return false;  // between the two ends: the line of purples
    // angle_ decreases: find the first index whose angle is <= a, starting from the bucket's
    // lower bound (its entry is the answer for the bucket's top angle).
    const int bucket = std::min(static_cast<int>((a - lo) * bucket_scale_), static_cast<int>(bucket_first_.size()) - 1);
    size_t j = bucket_first_[bucket];
    while (j < angle_.size() && angle_[j] > a) ++j;
    if (j == 0) j = 1;
    if (j >= angle_.size()) j = angle_.size() - 1;
    const size_t i = j - 1;
    double s = 0.0;
    if (!ray_segment(white_, dir, points_[i], points_[j], t, s)) return false;
    s = std::clamp(s, 0.0, 1.0);
    wavelength_nm = wavelengths_[i] + s * (wavelengths_[j] - wavelengths_[i]);
    return true;
}

double DominantWavelengthFinder::hit_purple_line(const Eigen::Vector2d& dir) const {
    double t = 0.0, s = 0.0;
    ray_segment(white_, dir, points_.front(), points_.back(), t, s);
    return t;
}

DominantWavelength DominantWavelengthFinder::find(const Eigen::Vector2d& colour_xy) const {
    DominantWavelength out;
    const Eigen::Vector2d dir = colour_xy - white_;
    if (!(dir.norm() > kGreyEpsilon)) return out;  // white, grey, or NaN (black)
    double nm = 0.0, t = 0.0;
    if (hit_locus(dir, nm, t)) {
        out.wavelength_nm = nm;
        out.purity = 1.0 / t;
        return out;
    }
    // A purple: purity against the line of purples, hue from the opposite side of the locus.
    out.complementary = true;
    out.purity = 1.0 / hit_purple_line(dir);
    double t_opposite = 0.0;
    if (hit_locus(-dir, nm, t_opposite)) out.wavelength_nm = nm;
    return out;
}

}  // namespace huecap
