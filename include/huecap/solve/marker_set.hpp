#pragma once
// Marker sets: which markers a capture carries, the colour class of each (for the colour-marker
// capture) and how every joint centre follows from them. Shipped sets live in skeletons/*.json
// (see skeletons/README.md for the format); each names the skeleton template it drives.
//
// A joint's target in one frame is
//     centre = sum_i w_i * m_i / sum_i w_i                      (weighted mean of named markers)
//            + F * (offset + offset_per_width * |b - a|)        (optional)
// where F = [x y z] is an orthonormal frame built from markers: x along (x_to - x_from), y from
// (y_to - y_from) made orthogonal to x, z = x cross y; a and b are the `width` markers. Every
// endpoint is the mean of one or more named markers. A target is missing in a frame when any
// marker it uses is missing there.
//
// A formula may also name a `cluster` of three or more markers on the same segment (a thigh
// or shank plate). Where a file lacks the formula's own markers (a walk recorded after the
// knee markers were taken off), the joint follows the cluster rigidly, at the place in the
// cluster's frame that a static trial carrying both measured (`huecap solve --calibrate`).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "huecap/data_folder.hpp"

namespace huecap {

struct MarkerDefinition {
    std::string name;
    std::string colour;  // colour class in skeletons/marker_colours.json; empty for passive sets
    std::string joint;   // the joint whose target it (first) feeds
    bool optional = false;
    std::vector<std::string> aliases;  // other spellings files use ("L.ASIS", "EIAS gauche")
};

// A point as the mean of named markers.
using MarkerMean = std::vector<std::string>;

struct MarkerFrame {
    MarkerMean x_from, x_to;  // x axis direction
    MarkerMean y_from, y_to;  // second direction, made orthogonal to x
};

struct JointFormula {
    std::string joint;
    std::vector<std::string> markers;  // the weighted mean's markers
    std::vector<double> weights;       // one per marker
    std::optional<MarkerFrame> frame;  // present when the formula has an offset
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();            // metres, in the frame
    Eigen::Vector3d offset_per_width = Eigen::Vector3d::Zero();  // times |width_to - width_from|
    MarkerMean width_from, width_to;
    std::vector<std::string> cluster;  // >= 3 markers the joint is rigid with, or empty
    // The joint's place in the cluster frame when the set itself gives it (inferred sets); then
    // no "mean" is needed and no static trial.
    std::optional<Eigen::Vector3d> cluster_offset;
    double weight = 1.0;    // weight of this joint's target in the solver's cost
    bool optional = false;  // not an error when its markers are absent from the file

    // Every marker name the formula reads, without repeats.
    std::vector<std::string> all_markers() const;
};

struct MarkerSet {
    std::string name;
    std::string description;
    std::string default_skeleton;  // a skeleton template name or file, "" when none
    std::vector<MarkerDefinition> markers;
    std::vector<JointFormula> joints;

    const MarkerDefinition* find_marker(const std::string& name) const;
    const JointFormula* find_joint(const std::string& joint) const;
};

// Parses a marker set document; `source` names it in error messages. Throws ParseError.
MarkerSet parse_marker_set(const std::string& json_text, const std::string& source);
MarkerSet load_marker_set(const std::filesystem::path& file);
// A shipped set by name ("paper15", "cmu41", ...) or a path to a .json file. Throws Error
// listing the shipped names when neither exists.
MarkerSet find_marker_set(const std::string& name_or_path);
// Names of the marker sets shipped in skeletons_dir().
std::vector<std::string> shipped_marker_sets();


// Labels as capture software writes them: "Male:LKNE" -> "LKNE" (subject prefix removed).
std::string strip_subject_prefix(const std::string& label);
// Unlabelled points ("*0", "*12", "" ) that no marker set can use.
bool is_unlabelled(const std::string& label);

}  // namespace huecap
