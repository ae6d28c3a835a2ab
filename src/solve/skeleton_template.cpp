#include "huecap/solve/skeleton_template.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "huecap/atomic_file.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/name_map.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/units.hpp"
#include "huecap/data_folder.hpp"
#include "json_fields.hpp"

namespace huecap {

namespace fs = std::filesystem;

double hinge_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
    const Eigen::Quaterniond u = q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
    return 2.0 * std::atan2(u.vec().dot(axis), u.w());
}
using namespace json_fields;

const char* role_name(Role role) {
    static const char* const names[kRoleCount] = {
        "pelvis",     "chest",   "neck",    "head",  "l_shoulder", "l_elbow",
        "l_wrist",    "r_shoulder", "r_elbow", "r_wrist", "l_hip",  "l_knee",
        "l_ankle",    "l_toe",   "r_hip",   "r_knee", "r_ankle",    "r_toe"};
    return names[static_cast<int>(role)];
}

// The Role a canonical joint name plays, -1 for spine and clavicles (no role).
static int role_of(const std::string& canonical) {
    for (int r = 0; r < kRoleCount; ++r)
        if (canonical == role_name(static_cast<Role>(r))) return r;
    return -1;
}

// Roles not set explicitly, from the joint name maps (skeletons/maps): the maps in order of fit
// to the rig, each role from the first map that names one of the rig's joints for it (a joint
// plays one role). Rigs that mix schemes (L_Thigh with l_knee) resolve through several maps.
static void guess_roles(SkeletonTemplate& t) {
    const std::vector<bool> explicit_role = [&] {
        std::vector<bool> e(kRoleCount);
        for (int r = 0; r < kRoleCount; ++r) e[r] = t.roles[r] >= 0;
        return e;
    }();
    std::set<int> taken(t.roles.begin(), t.roles.end());
    const std::vector<const NameMap*> maps = name_maps_by_fit(t.skeleton, shipped_name_maps());
    for (const NameMap* map : maps) {
        for (const auto& [canonical, joint] : match_joints(t.skeleton, *map)) {
            const int r = role_of(canonical);
            if (r < 0 || t.roles[r] >= 0 || taken.count(joint)) continue;
            t.roles[r] = joint;
            taken.insert(joint);
        }
    }
    auto parent = [&](int joint) { return t.skeleton.joints[joint].parent; };
    if (t.roles[static_cast<int>(Role::Pelvis)] < 0) t.roles[static_cast<int>(Role::Pelvis)] = 0;
    // The chest is the spine joint the neck hangs from: where a rig has more spine joints than
    // its scheme names (Spine1 named, the neck below Spine3), or none named, that joint. Joints
    // the best-fitting map names (CMU's lowerneck, below its Neck) keep the chest where it is.
    const auto named_by_best_map = [&](int joint) {
        if (maps.empty()) return false;
        const std::string key = joint_name_key(t.skeleton.joints[joint].name);
        for (const auto& [canonical, spellings] : maps.front()->joints)
            for (const auto& spelling : spellings)
                if (joint_name_key(spelling) == key) return true;
        return false;
    };
    const int neck = t.role(Role::Neck);
    int& chest = t.roles[static_cast<int>(Role::Chest)];
    if (neck > 0 && !explicit_role[static_cast<int>(Role::Chest)]) {
        bool below_chest = false;
        for (int j = parent(neck); chest >= 0 && j != kNoParent && !below_chest && !named_by_best_map(j); j = parent(j))
            below_chest = parent(j) == chest;
        if (chest < 0 || below_chest) chest = parent(neck);
    }
}

SkeletonTemplate template_from_skeleton(const Skeleton& skeleton, const std::string& name) {
    skeleton.validate();
    SkeletonTemplate t;
    t.name = name;
    t.skeleton = skeleton;
    t.hinges.assign(skeleton.joints.size(), std::nullopt);
    guess_roles(t);
    return t;
}

static std::vector<Channel> parse_channels(const json& j, const std::string& source, const std::string& field) {
    static const std::map<std::string, Channel> by_name = {
        {"Xposition", Channel::Xposition}, {"Yposition", Channel::Yposition}, {"Zposition", Channel::Zposition},
        {"Xrotation", Channel::Xrotation}, {"Yrotation", Channel::Yrotation}, {"Zrotation", Channel::Zrotation}};
    if (!j.is_array()) fail(source, field, "expected a list such as [\"Zrotation\", \"Xrotation\", \"Yrotation\"]");
    std::vector<Channel> out;
    for (const auto& c : j) {
        const auto it = c.is_string() ? by_name.find(c.get<std::string>()) : by_name.end();
        if (it == by_name.end()) fail(source, field, "unknown channel " + c.dump());
        out.push_back(it->second);
    }
    return out;
}

SkeletonTemplate parse_skeleton_template(const std::string& text, const std::string& source) {
    const json doc = parse_document(text, source);
    check_format(doc, "huecap-skeleton", source);
    SkeletonTemplate t;
    t.name = string_field(doc, "name", source, "", true);
    t.description = string_field(doc, "description", source, "", false);
    double scale = 1.0;
    if (const std::string units = string_field(doc, "units", source, "", false); !units.empty()) {
        const auto s = metres_per_unit(units);
        if (!s) fail(source, "units", "unknown unit '" + units + "' (m, cm, mm, in)");
        scale = *s;
    }
    const auto joints = doc.find("joints");
    if (joints == doc.end() || !joints->is_array() || joints->empty())
        fail(source, "joints", "expected a non-empty list of joints");
    std::vector<std::optional<Hinge>> hinges;
    std::map<std::string, int> index;  // joints by name, for the parents (a file may list thousands)
    for (std::size_t i = 0; i < joints->size(); ++i) {
        const json& j = (*joints)[i];
        const std::string path = "joints[" + std::to_string(i) + "].";
        if (!j.is_object()) fail(source, path, "expected {\"name\", \"parent\", \"offset\"}");
        Joint joint;
        joint.name = string_field(j, "name", source, path, true);
        const std::string parent = string_field(j, "parent", source, path, false);
        if (i == 0 && !parent.empty()) fail(source, path + "parent", "the first joint is the root: null");
        if (i > 0) {
            if (parent.empty()) fail(source, path + "parent", "only the first joint may be the root");
            const auto it = index.find(parent);
            joint.parent = it == index.end() ? -1 : it->second;
            if (joint.parent < 0)
                fail(source, path + "parent", "joint '" + parent + "' is not listed before '" + joint.name + "'");
        }
        if (!j.contains("offset")) fail(source, path + "offset", "missing (metres from the parent)");
        joint.offset = vector3(j["offset"], source, path + "offset") * scale;
        if (j.contains("end_site")) joint.end_site = vector3(j["end_site"], source, path + "end_site") * scale;
        joint.channels = j.contains("channels") ? parse_channels(j["channels"], source, path + "channels")
                                                : default_channels(i == 0);
        std::optional<Hinge> hinge;
        if (const auto h = j.find("hinge"); h != j.end()) {
            Hinge hg;
            if (!h->is_object() || !h->contains("axis")) fail(source, path + "hinge", "expected {\"axis\": [x, y, z], \"range\": [min, max]}");
            hg.axis = vector3((*h)["axis"], source, path + "hinge.axis");
            if (hg.axis.norm() < 1e-9) fail(source, path + "hinge.axis", "must not be zero");
            hg.axis.normalize();
            if (h->contains("range")) {
                const json& r = (*h)["range"];
                if (!r.is_array() || r.size() != 2) fail(source, path + "hinge.range", "expected [min, max] in degrees");
                hg.min_degrees = number(r[0], source, path + "hinge.range");
                hg.max_degrees = number(r[1], source, path + "hinge.range");
                if (!(hg.min_degrees <= 0 && 0 <= hg.max_degrees))
                    fail(source, path + "hinge.range", "must contain 0 (the rest pose)");
            }
            hinge = hg;
        }
        index.emplace(joint.name, static_cast<int>(t.skeleton.joints.size()));  // the first of a repeated name, as find()
        t.skeleton.joints.push_back(joint);
        hinges.push_back(hinge);
    }
    try {
        t.skeleton.validate();
    } catch (const Error& e) {
        throw ParseError(source, "joints", e.what());
    }
    t.hinges = hinges;
    if (const auto roles = doc.find("roles"); roles != doc.end()) {
        if (!roles->is_object()) fail(source, "roles", "expected {\"l_knee\": \"LeftLeg\", ...}");
        for (auto it = roles->begin(); it != roles->end(); ++it) {
            const int r = role_of(it.key());
            if (r < 0) fail(source, "roles." + it.key(), "unknown role (pelvis, chest, neck, head, l_knee, ...)");
            const int joint = it.value().is_string() ? t.skeleton.find(it.value().get<std::string>()) : -1;
            if (joint < 0) fail(source, "roles." + it.key(), "names no joint of this skeleton: " + it.value().dump());
            t.roles[r] = joint;
        }
    }
    guess_roles(t);
    return t;
}

SkeletonTemplate load_skeleton_template(const fs::path& file) {
    if (lower_extension(file) == ".bvh") {
        // The motion too: it tells which joints translate (constant position channels are offsets).
        return template_from_skeleton(read_bvh(file).skeleton, file.stem().string());
    }
    return parse_skeleton_template(read_file(file), file.string());
}

std::vector<std::string> shipped_skeleton_templates() {
    std::vector<std::string> out;
    std::error_code ec;
    const std::string suffix = ".skeleton.json";
    for (const auto& e : fs::directory_iterator(skeletons_dir(), ec)) {
        const std::string n = e.path().filename().string();
        if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
            out.push_back(n.substr(0, n.size() - suffix.size()));
    }
    std::sort(out.begin(), out.end());
    return out;
}

SkeletonTemplate find_skeleton_template(const std::string& name_or_path) {
    std::error_code ec;
    if (fs::is_regular_file(name_or_path, ec)) return load_skeleton_template(name_or_path);
    const fs::path shipped = skeletons_dir() / (name_or_path + ".skeleton.json");
    if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(shipped, ec))
        return load_skeleton_template(shipped);
    std::string names;
    for (const auto& n : shipped_skeleton_templates()) names += (names.empty() ? "" : ", ") + n;
    throw Error("unknown skeleton '" + name_or_path + "': not a file, and not one of the shipped templates (" +
                names + ") in " + skeletons_dir().string());
}

}  // namespace huecap
