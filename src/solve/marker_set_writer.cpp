#include "huecap/solve/marker_set_writer.hpp"

#include <nlohmann/json.hpp>

#include "huecap/atomic_file.hpp"

namespace huecap {

namespace {

using nlohmann::ordered_json;

ordered_json vec(const Eigen::Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json mean_list(const MarkerMean& m) { return m.size() == 1 ? ordered_json(m[0]) : ordered_json(m); }

}  // namespace

std::string marker_set_json(const MarkerSet& set) {
    ordered_json j;
    j["format"] = "huecap-markerset";
    j["version"] = 1;
    j["name"] = set.name;
    j["description"] = set.description;
    if (!set.default_skeleton.empty()) j["skeleton"] = set.default_skeleton;
    ordered_json markers = ordered_json::array();
    for (const auto& m : set.markers) {
        ordered_json d{{"name", m.name}};
        if (!m.colour.empty()) d["colour"] = m.colour;
        if (!m.joint.empty()) d["joint"] = m.joint;
        if (m.optional) d["optional"] = true;
        if (!m.aliases.empty()) d["aliases"] = m.aliases;
        markers.push_back(d);
    }
    j["markers"] = markers;
    ordered_json joints = ordered_json::object();
    for (const auto& f : set.joints) {
        ordered_json o;
        if (!f.markers.empty()) {
            bool equal = true;
            for (double w : f.weights) equal = equal && w == f.weights[0];
            if (equal) {
                o["mean"] = f.markers;
            } else {
                ordered_json w = ordered_json::object();
                for (std::size_t i = 0; i < f.markers.size(); ++i) w[f.markers[i]] = f.weights[i];
                o["mean"] = w;
            }
        }
        if (f.frame) {
            o["frame"] = {{"x", {mean_list(f.frame->x_from), mean_list(f.frame->x_to)}},
                          {"y", {mean_list(f.frame->y_from), mean_list(f.frame->y_to)}}};
            o["offset"] = vec(f.offset);
            if (!f.width_from.empty()) {
                o["offset_per_width"] = vec(f.offset_per_width);
                o["width"] = {mean_list(f.width_from), mean_list(f.width_to)};
            }
        }
        if (!f.cluster.empty()) o["cluster"] = f.cluster;
        if (f.cluster_offset) o["cluster_offset"] = vec(*f.cluster_offset);
        if (f.weight != 1.0) o["weight"] = f.weight;
        if (f.optional) o["optional"] = true;
        joints[f.joint] = o;
    }
    j["joints"] = joints;
    return j.dump(2) + "\n";
}

std::string skeleton_template_json(const SkeletonTemplate& t) {
    ordered_json j;
    j["format"] = "huecap-skeleton";
    j["version"] = 1;
    j["name"] = t.name;
    j["description"] = t.description;
    j["units"] = "m";
    ordered_json joints = ordered_json::array();
    for (int i = 0; i < t.skeleton.joint_count(); ++i) {
        const Joint& jt = t.skeleton.joints[i];
        ordered_json o{{"name", jt.name},
                       {"parent", jt.parent < 0 ? ordered_json(nullptr) : ordered_json(t.skeleton.joints[jt.parent].name)},
                       {"offset", vec(jt.offset)}};
        if (jt.end_site) o["end_site"] = vec(*jt.end_site);
        if (i < static_cast<int>(t.hinges.size()) && t.hinges[i]) {
            const Hinge& h = *t.hinges[i];
            o["hinge"] = {{"axis", vec(h.axis)}, {"range", {h.min_degrees, h.max_degrees}}};
        }
        joints.push_back(o);
    }
    j["joints"] = joints;
    return j.dump(2) + "\n";
}

void write_marker_set_files(const MarkerSet& set, const SkeletonTemplate& skeleton, const std::filesystem::path& path) {
    std::string stem = path.filename().string();
    if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
    const std::filesystem::path skeleton_path = path.parent_path() / (stem + ".skeleton.json");
    MarkerSet named = set;
    named.default_skeleton = skeleton_path.filename().string();
    write_file_atomically(skeleton_path, skeleton_template_json(skeleton));
    write_file_atomically(path, marker_set_json(named));
}

}  // namespace huecap
