#include "huecap/render/body_scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "huecap/detect/marker_colours_file.hpp"
#include "huecap/solve/marker_set.hpp"

namespace huecap::render {

namespace {
bool is_toe(const std::string& name) {
    std::string n = name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    return n.find("toe") != std::string::npos;
}

bool is_head(const std::string& name) {
    std::string n = name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    return n.find("head") != std::string::npos && n.find("end") == std::string::npos;
}


// A bone from a (ball radius ra, 0 for none) to b (rb), full radius r.
void add_bone(Scene& scene, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double ra,
              double rb, const Colour& colour) {
    const double length = (b - a).norm();
    if (ra <= 0 && rb <= 0) {
        scene.capsules.push_back({a, b, r, colour});
        return;
    }
    const Eigen::Vector3d dir = (b - a) / length;
    const double neck = 0.35 * std::max(ra, rb);
    const double start = ra > 0 ? ra + r : 0.0, end = length - (rb > 0 ? rb + r : 0.0);
    if (end > start) {
        scene.capsules.push_back({a + start * dir, a + end * dir, r, colour});
        if (ra > 0) scene.capsules.push_back({a, a + start * dir, std::min(neck, r), colour});
        if (rb > 0) scene.capsules.push_back({a + end * dir, b, std::min(neck, r), colour});
    } else {
        scene.capsules.push_back({a, b, std::min(neck, r), colour});
    }
}

}  // namespace

void add_body(Scene& scene, const Skeleton& skeleton, const std::vector<Eigen::Isometry3d>& world,
              const BodyStyle& style, const std::vector<double>& clearance) {
    const double height = std::max(skeleton.rest_height(), 1e-3);
    auto radius_for = [&](double length) {
        double r = std::clamp(style.radius_per_length * length, style.min_radius_per_height * height,
                              style.max_radius_per_height * height);
        return style.max_radius > 0 ? std::min(r, style.max_radius) : r;
    };
    auto ball = [&](int j) { return j < static_cast<int>(clearance.size()) ? clearance[j] : 0.0; };
    for (int j = 0; j < skeleton.joint_count(); ++j) {
        const Joint& joint = skeleton.joints[j];
        const Eigen::Vector3d p = world[j].translation();
        if (style.joints)
            scene.spheres.push_back({p, style.joint_radius_per_height * height, style.joint_colour, false});
        if (!style.body) continue;
        if (is_toe(joint.name) && joint.parent != kNoParent && ball(joint.parent) > 0) {
            // A foot under a marked ankle lies low, along the sole: a foot bone drawn from the
            // ankle centre would cover the ankle ball whenever the toes point at the camera.
            const Eigen::Vector3d o = joint.offset;
            const Eigen::Vector3d tip = o + (joint.end_site ? *joint.end_site : Eigen::Vector3d::Zero());
            const double sole = o.y() - 0.1 * o.norm();
            const double r = std::min(0.1 * o.norm(), 0.6 * ball(joint.parent));
            const Eigen::Isometry3d& ankle = world[joint.parent];
            scene.capsules.push_back({ankle * Eigen::Vector3d(o.x(), sole + r * 0.5, -0.35 * o.norm()),
                                      ankle * Eigen::Vector3d(tip.x(), sole + r * 0.5, tip.z()), r, style.body_colour});
            continue;
        }
        if (joint.parent != kNoParent) {
            const Eigen::Vector3d q = world[joint.parent].translation();
            const double length = (p - q).norm();
            if (length > 0.005 * height)
                add_bone(scene, q, p, radius_for(length), ball(joint.parent), ball(j), style.body_colour);
        }
        if (joint.end_site) {
            const Eigen::Vector3d e = world[j] * *joint.end_site;
            const double length = joint.end_site->norm();
            if (length < 0.005 * height) continue;
            if (is_head(joint.name)) {
                // A head ball above the joint, clear of a marker ball on the joint itself.
                const double r = 0.55 * length;
                const double lift = std::max(0.92 * length, ball(j) + r + 0.003);
                scene.spheres.push_back({p + lift * (e - p) / length, r, style.body_colour, false});
            } else {
                add_bone(scene, p, e, 0.7 * radius_for(length), ball(j), 0.0, style.body_colour);
            }
        }
    }
}

void add_markers(Scene& scene, const std::vector<Eigen::Vector3d>& positions,
                 const std::vector<Colour>& colours, double radius) {
    for (std::size_t i = 0; i < positions.size(); ++i)
        if (positions[i].allFinite())
            scene.spheres.push_back(
                {positions[i], radius, colours.empty() ? Colour(Colour::Ones()) : colours[i], true});
}

std::vector<Colour> marker_display_colours(const std::vector<std::string>& names,
                                           const std::string& marker_set, const Colour& fallback) {
    const MarkerSet set = find_marker_set(marker_set);
    const MarkerColourSet palette = default_marker_colours();
    std::vector<Colour> out;
    for (const auto& name : names) {
        const MarkerDefinition* m = set.find_marker(name);
        const int k = m ? palette.index_of(m->colour) : -1;
        if (k < 0) {
            out.push_back(fallback);
            continue;
        }
        const auto& c = palette.classes[k].display_srgb;
        out.emplace_back(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f);
    }
    return out;
}

void fit_ground(Scene& scene, const std::vector<Eigen::Vector3d>& points) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : points)
        if (p.allFinite()) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    if (!(lo.x() <= hi.x())) return;
    scene.ground.centre = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.0, 0.5 * (lo.z() + hi.z()));
    scene.ground.half_extent = std::max({scene.ground.half_extent, hi.x() - lo.x() + 3.0, hi.z() - lo.z() + 3.0});
}

}  // namespace huecap::render
