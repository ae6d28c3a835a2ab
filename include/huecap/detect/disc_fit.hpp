#pragma once
// The whole disc behind a partly hidden marker.
//
// A marker is a ball, so its image is a disc. When a limb in front hides part of it, the
// coverage centroid moves towards the visible part (by up to half a radius), and since the two
// cameras see different parts hidden, the triangulated marker lands tens of centimetres off in
// depth. The visible arc of the outline still lies on the disc's circle, while the occluder's
// edge lies inside it and faces another way. So the circle is fitted to the outline points that
// are not inside it and face away from its centre, starting from the smallest circle that holds
// them all, which is the disc's own circle whenever the visible arc spans half the circle or more.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace huecap {

struct OutlinePoint {
    Eigen::Vector2d at = Eigen::Vector2d::Zero();
    Eigen::Vector2d outward = Eigen::Vector2d::UnitX();  // unit normal, away from the blob
};

// The outline of a blob seen from `centre` (inside it), from its coverage map
// (`coverage[y * width + x]` in [0, 1], pixel centres at origin + (x, y)): along each of `rays`
// evenly spread rays, the point at the distance the coverage along the ray adds up to. Appends
// `rays` points to `outline`.
void ray_outline(const std::vector<float>& coverage, int width, int height, const Eigen::Vector2d& origin,
                 const Eigen::Vector2d& centre, int rays, std::vector<OutlinePoint>& outline);

// Rays of a blob's outline: kDiscOutlineRays for one disc (the partial-disc fit), twice as many
// for a blob tried as two merged markers, which is long (merged_blob_split.hpp). Ray k of the
// first is ray 2k of the second to the last bit, so one tracing serves both (every_other_ray).
constexpr int kDiscOutlineRays = 48;
constexpr int kMergedOutlineRays = 2 * kDiscOutlineRays;

// The outline `ray_outline` gives with half the rays, from one it gave (an even number of rays,
// the whole of `outline`) around the same centre: every other point, with its normal taken
// again from its new neighbours. Replaces `half`.
void every_other_ray(const std::vector<OutlinePoint>& outline, std::vector<OutlinePoint>& half);

// A circle in the image, pixels.
struct Circle {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius = 0.0;
};

// The Gauss-Newton normal equations of a circle (centre x, y, radius) over outline points: the
// sums of j j^T and j r for Jacobian rows j = (jx, jy, -1) and residuals r, element by element
// as Eigen's products add them, in registers (a local of the fit, not memory it waits on).
struct CircleNormalSums {
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0, xr = 0, yr = 0, zr = 0;
    void add(double jx, double jy, double r) {
        xx += jx * jx;
        xy += jx * jy;
        xz += jx * -1.0;
        yy += jy * jy;
        yz += jy * -1.0;
        zz += -1.0 * -1.0;
        xr += jx * r;
        yr += jy * r;
        zr += -1.0 * r;
    }
    Eigen::Matrix3d jtj() const { return (Eigen::Matrix3d() << xx, xy, xz, xy, yy, yz, xz, yz, zz).finished(); }
    Eigen::Vector3d jtr() const { return {xr, yr, zr}; }
};

// Up to `max_steps` Gauss-Newton steps on the geometric distance of the outline's points to
// `circle` (only the points whose `use[k]` is set; all when `use` is null), stopping once a
// step is shorter than `stop_step`. False, with `circle` as the last good step left it, when
// fewer than 3 points count or a step is not finite.
bool refine_circle(const std::vector<OutlinePoint>& outline, const std::uint8_t* use, int max_steps, double stop_step,
                   Circle& circle);

// The arc (degrees) that 72 bins of 5 degrees round a centre cover: 360 minus the longest cyclic
// run of empty bins.
double covered_arc_deg(const std::array<bool, 72>& bins);

// The bin of 72 (5 degrees each, the first from -180 degrees) that direction (x, y) points into:
// min(71, (atan2(y, x) + pi) / (2 pi) * 72) to the last bit, which a polynomial arctangent
// decides for all but directions within a millionth of a radian of a bin's edge (those, and
// (0, 0), are asked of std::atan2).
std::size_t angle_bin_72(double x, double y);

struct DiscFitOptions {
    // An outline point further inside the circle than this is the occluder's edge, not the
    // disc's: generous at first (pixels plus a fraction of the radius; the enclosing circle can be
    // too large by the outline's noise), halved each round down to the final tolerance.
    double first_inside_tolerance_px = 0.6;
    double first_inside_tolerance_of_radius = 0.08;
    double inside_tolerance_px = 0.4;
    // An outline point further outside than this is noise.
    double outside_tolerance_px = 1.0;
    // A point on the disc's circle faces away from its centre; one whose outline normal is
    // further than this from that direction is on the occluder's edge.
    double max_normal_angle_deg = 30.0;
    int rounds = 6;  // reject / refit rounds
    // An outline point this far inside the fitted circle (pixels plus a fraction of the radius)
    // shows a part of the disc hidden.
    double hidden_depth_px = 0.8;
    double hidden_depth_of_radius = 0.1;
};

struct DiscFit {
    bool ok = false;  // enough points on the circle, over enough of it, closely
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius = 0.0;
    int inliers = 0;       // outline points on the fitted circle
    double rms_px = 0.0;   // their distance from it
    double arc_deg = 0.0;  // how much of the circle they span (360 minus the largest gap)
    int hidden = 0;        // outline points well inside the circle: where something hides the disc
};

// Needs 8 points on the circle spanning 150 degrees or more for `ok`.
DiscFit fit_visible_disc(const std::vector<OutlinePoint>& outline, const DiscFitOptions& options = {});

}  // namespace huecap
