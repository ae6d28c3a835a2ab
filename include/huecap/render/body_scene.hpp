#pragma once
// Turning a posed skeleton or a frame of markers into scene shapes. The body is drawn like an
// artist's mannequin: one capsule per bone, limbs thinner than the marker balls at the joints,
// so that a marker on a joint centre (the paper15 marker set) stays in sight unless another body
// part passes in front of it.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "huecap/render/scene.hpp"
#include "huecap/skeleton.hpp"

namespace huecap::render {

struct BodyStyle {
    bool body = true;                 // capsules per bone, a ball for the head
    Colour body_colour{0.66f, 0.64f, 0.62f};  // neutral: no hue a marker class accepts
    // Bone radius: radius_per_length x bone length, clamped to [min, max] x rest height and to
    // max_radius (metres, 0 for no limit).
    double radius_per_length = 0.13;
    double min_radius_per_height = 0.008;
    double max_radius_per_height = 0.03;
    double max_radius = 0.0;
    bool joints = true;               // a small ball on every joint
    Colour joint_colour{0.42f, 0.44f, 0.48f};
    double joint_radius_per_height = 0.012;
};

// Adds the body of a skeleton posed by its joints' world transforms (world_transforms()).
// clearance: empty, or per joint the radius of a marker ball on it (0 for none). Near such a
// joint a bone narrows to a thin neck (0.35 of the ball's radius) and its full-width part stops
// clear of the ball, so that a limb seen side-on hides none of the ball's rim: the ball's
// visible centroid stays on its centre.
void add_body(Scene& scene, const Skeleton& skeleton, const std::vector<Eigen::Isometry3d>& world,
              const BodyStyle& style, const std::vector<double>& clearance = {});

// Adds one marker ball per finite position (is_marker set, in the order given).
// colours: one per position, or empty for white.
void add_markers(Scene& scene, const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Colour>& colours, double radius);

// Display colours of named markers: the paper15 colour of each name (via the marker set and
// skeletons/marker_colours.json), `fallback` for names the set does not know.
std::vector<Colour> marker_display_colours(const std::vector<std::string>& names,
                                           const std::string& marker_set = "paper15",
                                           const Colour& fallback = Colour(0.95f, 0.95f, 0.95f));

// The floor under a set of points: grid centred below them, large enough to hold them.
void fit_ground(Scene& scene, const std::vector<Eigen::Vector3d>& points);

}  // namespace huecap::render
