#include "huecap/solve/marker_set.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "huecap/atomic_file.hpp"
#include "json_fields.hpp"

namespace huecap {

namespace fs = std::filesystem;
using namespace json_fields;

std::vector<std::string> JointFormula::all_markers() const {
    std::vector<std::string> out;
    std::set<std::string> seen;  // a formula may name tens of thousands of markers
    auto add = [&](const std::vector<std::string>& names) {
        for (const auto& n : names)
            if (seen.insert(n).second) out.push_back(n);
    };
    add(markers);
    if (frame) {
        add(frame->x_from), add(frame->x_to), add(frame->y_from), add(frame->y_to);
        add(width_from), add(width_to);
    }
    return out;
}

const MarkerDefinition* MarkerSet::find_marker(const std::string& n) const {
    for (const auto& m : markers)
        if (m.name == n) return &m;
    return nullptr;
}

const JointFormula* MarkerSet::find_joint(const std::string& joint) const {
    for (const auto& j : joints)
        if (j.joint == joint) return &j;
    return nullptr;
}

static JointFormula parse_formula(const json& j, const std::string& joint, const std::string& source) {
    const std::string path = "joints." + joint + ".";
    if (!j.is_object()) fail(source, "joints." + joint, "expected an object such as {\"mean\": [\"LKNE\"]}");
    JointFormula f;
    f.joint = joint;
    const auto mean = j.find("mean");
    const bool cluster_only = mean == j.end() && j.contains("cluster") && j.contains("cluster_offset");
    if (mean == j.end() && !cluster_only) fail(source, path + "mean", "missing: the markers whose mean is the joint");
    if (cluster_only) {
        // placed in its cluster's frame alone (below)
    } else if (mean->is_object()) {  // {"LASI": 1, "RASI": 1}
        for (auto it = mean->begin(); it != mean->end(); ++it) {
            f.markers.push_back(it.key());
            f.weights.push_back(number(it.value(), source, path + "mean." + it.key()));
        }
        if (f.markers.empty()) fail(source, path + "mean", "names no marker");
    } else {
        f.markers = names(*mean, source, path + "mean");
        f.weights.assign(f.markers.size(), 1.0);
    }
    double total = 0;
    for (double w : f.weights) {
        if (w < 0) fail(source, path + "mean", "weights must not be negative");
        total += w;
    }
    if (!cluster_only && total <= 0) fail(source, path + "mean", "weights sum to zero");
    if (const auto fr = j.find("frame"); fr != j.end()) {
        if (!fr->is_object()) fail(source, path + "frame", "expected {\"x\": [from, to], \"y\": [from, to]}");
        MarkerFrame frame;
        auto axis = [&](const char* key, MarkerMean& from, MarkerMean& to) {
            const auto a = fr->find(key);
            if (a == fr->end() || !a->is_array() || a->size() != 2)
                fail(source, path + "frame." + key, "expected [from, to] (marker names or lists)");
            from = names((*a)[0], source, path + "frame." + key);
            to = names((*a)[1], source, path + "frame." + key);
        };
        axis("x", frame.x_from, frame.x_to);
        axis("y", frame.y_from, frame.y_to);
        f.frame = frame;
    }
    const bool has_offset = j.contains("offset") || j.contains("offset_per_width");
    if (has_offset && !f.frame) fail(source, path + "offset", "an offset needs a \"frame\" to be expressed in");
    if (j.contains("offset")) f.offset = vector3(j["offset"], source, path + "offset");
    if (j.contains("offset_per_width")) {
        f.offset_per_width = vector3(j["offset_per_width"], source, path + "offset_per_width");
        const auto w = j.find("width");
        if (w == j.end() || !w->is_array() || w->size() != 2)
            fail(source, path + "width", "offset_per_width needs \"width\": [from, to]");
        f.width_from = names((*w)[0], source, path + "width");
        f.width_to = names((*w)[1], source, path + "width");
    }
    if (j.contains("cluster")) {
        f.cluster = names(j["cluster"], source, path + "cluster");
        if (f.cluster.size() < 3) fail(source, path + "cluster", "needs three or more markers to define a frame");
    }
    if (j.contains("cluster_offset")) {
        if (f.cluster.empty()) fail(source, path + "cluster_offset", "needs a \"cluster\" to be expressed in");
        f.cluster_offset = vector3(j["cluster_offset"], source, path + "cluster_offset");
    }
    if (j.contains("weight")) {
        f.weight = number(j["weight"], source, path + "weight");
        if (!(f.weight > 0)) fail(source, path + "weight", "must be positive");
    }
    if (j.contains("optional")) {
        if (!j["optional"].is_boolean()) fail(source, path + "optional", "expected true or false");
        f.optional = j["optional"].get<bool>();
    }
    return f;
}

MarkerSet parse_marker_set(const std::string& text, const std::string& source) {
    const json doc = parse_document(text, source);
    check_format(doc, "huecap-markerset", source);
    MarkerSet set;
    set.name = string_field(doc, "name", source, "", true);
    set.description = string_field(doc, "description", source, "", false);
    set.default_skeleton = string_field(doc, "skeleton", source, "", false);

    const auto joints = doc.find("joints");
    if (joints == doc.end() || !joints->is_object() || joints->empty())
        fail(source, "joints", "expected an object mapping joint names to formulas");
    for (auto it = joints->begin(); it != joints->end(); ++it)
        set.joints.push_back(parse_formula(it.value(), it.key(), source));

    if (const auto markers = doc.find("markers"); markers != doc.end()) {
        if (!markers->is_array()) fail(source, "markers", "expected a list of {\"name\", \"colour\"}");
        std::set<std::string> seen;
        for (std::size_t i = 0; i < markers->size(); ++i) {
            const json& m = (*markers)[i];
            const std::string path = "markers[" + std::to_string(i) + "].";
            if (!m.is_object()) fail(source, path, "expected {\"name\": ..., \"colour\": ...}");
            MarkerDefinition d;
            d.name = string_field(m, "name", source, path, true);
            d.colour = string_field(m, "colour", source, path, false);
            d.joint = string_field(m, "joint", source, path, false);
            if (m.contains("optional")) d.optional = m["optional"].is_boolean() && m["optional"].get<bool>();
            if (m.contains("aliases")) d.aliases = names(m["aliases"], source, path + "aliases");
            if (!seen.insert(d.name).second) fail(source, path + "name", "marker " + d.name + " repeats");
            set.markers.push_back(d);
        }
    }
    // Every marker a formula reads must be declared; undeclared ones are declared here so that
    // a set may list only its formulas. (Looked up by name: a set may declare many thousands.)
    std::map<std::string, std::size_t> declared;
    for (std::size_t i = 0; i < set.markers.size(); ++i) declared.emplace(set.markers[i].name, i);
    for (const auto& f : set.joints) {
        std::vector<std::string> read = f.all_markers();
        read.insert(read.end(), f.cluster.begin(), f.cluster.end());
        for (const auto& n : read) {
            const auto [it, added] = declared.emplace(n, set.markers.size());
            if (added) set.markers.push_back({n, "", f.joint, f.optional, {}});
            MarkerDefinition& d = set.markers[it->second];
            if (d.joint.empty()) d.joint = f.joint;
        }
    }
    // Spellings per marker, also as one object: {"LASI": ["L.ASIS", "l asis"]}.
    if (const auto aliases = doc.find("aliases"); aliases != doc.end()) {
        if (!aliases->is_object()) fail(source, "aliases", "expected an object mapping marker names to other spellings");
        for (auto it = aliases->begin(); it != aliases->end(); ++it) {
            const auto d = declared.find(it.key());
            if (d == declared.end()) fail(source, "aliases." + it.key(), "names a marker no formula reads");
            const auto more = names(it.value(), source, "aliases." + it.key());
            auto& list = set.markers[d->second].aliases;
            list.insert(list.end(), more.begin(), more.end());
        }
    }
    std::set<std::string> joint_names;
    for (const auto& f : set.joints) joint_names.insert(f.joint);
    for (const auto& m : set.markers)
        if (!m.joint.empty() && !joint_names.count(m.joint))
            fail(source, "markers", "marker " + m.name + " follows joint " + m.joint +
                                        ", which has no formula under \"joints\"");
    return set;
}

MarkerSet load_marker_set(const fs::path& file) {
    return parse_marker_set(read_file(file), file.string());
}

static std::vector<std::string> shipped(const std::string& suffix, bool exclude_skeletons) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(skeletons_dir(), ec)) {
        const std::string n = e.path().filename().string();
        if (n.size() <= suffix.size() || n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0)
            continue;
        if (exclude_skeletons && n.find(".skeleton.json") != std::string::npos) continue;
        if (n == "marker_colours.json") continue;
        out.push_back(n.substr(0, n.size() - suffix.size()));
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> shipped_marker_sets() { return shipped(".json", true); }

static std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

MarkerSet find_marker_set(const std::string& name_or_path) {
    const fs::path as_path(name_or_path);
    std::error_code ec;
    if (fs::is_regular_file(as_path, ec)) return load_marker_set(as_path);
    const fs::path shipped_file = skeletons_dir() / (name_or_path + ".json");
    if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(shipped_file, ec))
        return load_marker_set(shipped_file);
    throw Error("unknown marker set '" + name_or_path + "': not a file, and not one of the shipped sets (" +
                joined(shipped_marker_sets()) + ") in " + skeletons_dir().string());
}

std::string strip_subject_prefix(const std::string& label) {
    const auto colon = label.rfind(':');
    return colon == std::string::npos ? label : label.substr(colon + 1);
}

bool is_unlabelled(const std::string& label) {
    const std::string n = strip_subject_prefix(label);
    if (n.empty()) return true;
    if (n[0] != '*') return false;
    return std::all_of(n.begin() + 1, n.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace huecap
