#include "huecap/solve/skeleton_template.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "huecap/atomic_file.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/units.hpp"
#include "huecap/solve/marker_set.hpp"
#include "json_fields.hpp"

namespace huecap {

namespace fs = std::filesystem;
using namespace json_fields;

const char* role_name(Role role) {
    static const char* const names[kRoleCount] = {
        "pelvis",     "chest",   "neck",    "head",  "l_shoulder", "l_elbow",
        "l_wrist",    "r_shoulder", "r_elbow", "r_wrist", "l_hip",  "l_knee",
        "l_ankle",    "l_toe",   "r_hip",   "r_knee", "r_ankle",    "r_toe"};
    return names[static_cast<int>(role)];
}

// Lower case, letters and digits only: "Left_Up-Leg" -> "leftupleg".
static std::string normalised(const std::string& name) {
    std::string out;
    for (char c : strip_subject_prefix(name))
        if (std::isalnum(static_cast<unsigned char>(c)))
            out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    return out;
}

// Spellings of each limb role for the left side, most specific first ("LeftArm" before
// "LeftShoulder", which is the clavicle in CMU and Mixamo rigs).
static const std::map<Role, std::vector<std::string>>& left_spellings() {
    static const std::map<Role, std::vector<std::string>> m = {
        {Role::LeftShoulder, {"leftarm", "leftupperarm", "lupperarm", "lshoulder", "leftshoulder", "lhumerus", "humerusl"}},
        {Role::LeftElbow, {"leftforearm", "lforearm", "leftelbow", "lelbow", "llowerarm", "leftlowerarm", "lradius", "radiusl"}},
        {Role::LeftWrist, {"lefthand", "lhand", "leftwrist", "lwrist", "handl"}},
        {Role::LeftHip, {"leftupleg", "leftthigh", "lthigh", "lefthip", "lhip", "lfemur", "femurl", "leftupperleg"}},
        {Role::LeftKnee, {"leftleg", "leftknee", "lknee", "lshin", "leftshin", "lcalf", "ltibia", "tibial", "leftlowerleg"}},
        {Role::LeftAnkle, {"leftfoot", "leftankle", "lankle", "lfoot", "ltalus", "talusl"}},
        {Role::LeftToe, {"lefttoebase", "lefttoe", "ltoe", "ltoes", "toesl", "lefttoes"}},
    };
    return m;
}

static std::string to_right(const std::string& s) {
    if (s.rfind("left", 0) == 0) return "right" + s.substr(4);
    if (s.rfind("l", 0) == 0) return "r" + s.substr(1);
    if (!s.empty() && s.back() == 'l') return s.substr(0, s.size() - 1) + "r";
    return s;
}

static Role right_of(Role left) {
    return static_cast<Role>(static_cast<int>(left) +
                             (left >= Role::LeftHip ? 4 : 3));  // enum layout: l_* then r_*
}

static void guess_roles(SkeletonTemplate& t) {
    std::map<std::string, int> by_name;
    for (int i = 0; i < t.skeleton.joint_count(); ++i) by_name.emplace(normalised(t.skeleton.joints[i].name), i);
    auto first_of = [&](const std::vector<std::string>& spellings) {
        for (const auto& s : spellings)
            if (const auto it = by_name.find(s); it != by_name.end()) return it->second;
        return -1;
    };
    auto set = [&](Role r, int joint) {
        if (t.roles[static_cast<int>(r)] < 0) t.roles[static_cast<int>(r)] = joint;
    };
    set(Role::Pelvis, first_of({"pelvis", "hips", "hip", "root"}));
    set(Role::Pelvis, 0);
    set(Role::Neck, first_of({"neck", "neck1", "lowerneck"}));
    set(Role::Head, first_of({"head"}));
    set(Role::Chest, first_of({"chest", "thorax", "upperchest", "torso"}));
    if (t.role(Role::Chest) < 0 && t.role(Role::Neck) > 0)
        set(Role::Chest, t.skeleton.joints[t.role(Role::Neck)].parent);
    for (const auto& [role, spellings] : left_spellings()) {
        set(role, first_of(spellings));
        std::vector<std::string> right;
        for (const auto& s : spellings) right.push_back(to_right(s));
        set(right_of(role), first_of(right));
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
            int r = -1;
            for (int k = 0; k < kRoleCount; ++k)
                if (it.key() == role_name(static_cast<Role>(k))) r = k;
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
