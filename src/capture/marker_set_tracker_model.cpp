#include "huecap/capture/marker_set_tracker_model.hpp"

#include "huecap/error.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

namespace {

// The template's rest pose with each upper arm and forearm turned to hang straight down from
// the shoulder, keeping their lengths.
std::vector<Eigen::Vector3d> arms_down_rest(const SkeletonTemplate& t) {
    std::vector<Eigen::Vector3d> rest = t.skeleton.rest_positions();
    auto hang = [&](Role shoulder, Role elbow, Role wrist) {
        const int s = t.role(shoulder), e = t.role(elbow), w = t.role(wrist);
        if (s < 0 || e < 0) return;
        const auto si = static_cast<std::size_t>(s), ei = static_cast<std::size_t>(e);
        const double upper = (rest[ei] - rest[si]).norm();
        const Eigen::Vector3d elbow_at = rest[si] - Eigen::Vector3d(0, upper, 0);
        if (w >= 0) {
            const auto wi = static_cast<std::size_t>(w);
            const double fore = (rest[wi] - rest[ei]).norm();
            rest[wi] = elbow_at - Eigen::Vector3d(0, fore, 0);
        }
        rest[ei] = elbow_at;
    };
    hang(Role::LeftShoulder, Role::LeftElbow, Role::LeftWrist);
    hang(Role::RightShoulder, Role::RightElbow, Role::RightWrist);
    return rest;
}

}  // namespace

TrackerModel tracker_model_from_marker_set(const MarkerSet& set, const MarkerColourSet& colours) {
    if (set.default_skeleton.empty())
        throw Error("marker set '" + set.name + "' names no skeleton template, which tracking needs for the rest pose");
    const SkeletonTemplate tmpl = find_skeleton_template(set.default_skeleton);
    const std::vector<Eigen::Vector3d> rest = arms_down_rest(tmpl);
    TrackerModel model;
    std::vector<int> joint_of_marker;
    for (const MarkerDefinition& d : set.markers) {
        if (d.colour.empty())
            throw Error("marker set '" + set.name + "': marker '" + d.name + "' has no colour, so it cannot be captured");
        TrackerMarker m;
        m.name = d.name;
        m.colour_class = colours.index_of(d.colour);
        if (m.colour_class < 0)
            throw Error("marker set '" + set.name + "': marker '" + d.name + "' has colour '" + d.colour +
                        "', which the marker colour file does not define");
        int joint = tmpl.skeleton.find(d.joint.empty() ? d.name : d.joint);
        if (joint < 0) joint = tmpl.skeleton.find(d.name);
        if (joint < 0)
            throw Error("marker set '" + set.name + "': marker '" + d.name + "' sits on joint '" + d.joint +
                        "', which skeleton '" + tmpl.name + "' does not have");
        m.rest_position = rest[static_cast<std::size_t>(joint)];
        model.markers.push_back(m);
        joint_of_marker.push_back(joint);
    }
    // A marker's parent: the marker on the nearest joint above its own (two markers on one
    // joint: the first one listed is the other's parent).
    for (std::size_t m = 0; m < model.markers.size(); ++m) {
        const auto marker_on = [&](int joint, std::size_t before) {
            for (std::size_t k = 0; k < before; ++k)
                if (joint_of_marker[k] == joint) return static_cast<int>(k);
            return -1;
        };
        int parent = marker_on(joint_of_marker[m], m);
        for (int j = tmpl.skeleton.joints[static_cast<std::size_t>(joint_of_marker[m])].parent; parent < 0 && j >= 0;
             j = tmpl.skeleton.joints[static_cast<std::size_t>(j)].parent)
            parent = marker_on(j, model.markers.size());
        model.markers[m].parent = parent;
    }
    return model;
}

std::vector<std::string> optional_marker_names(const MarkerSet& set) {
    std::vector<std::string> names;
    for (const MarkerDefinition& d : set.markers)
        if (d.optional) names.push_back(d.name);
    return names;
}

}  // namespace huecap
