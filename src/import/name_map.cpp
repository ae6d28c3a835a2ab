#include "huecap/import/name_map.hpp"
#include "huecap/data_folder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <set>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

// "mixamorig:LeftArm" -> "leftarm"; "Armature|Hips" -> "hips".
std::string short_name(const std::string& name) {
    const std::size_t cut = name.find_last_of(":|");
    std::string s = cut == std::string::npos ? name : name.substr(cut + 1);
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// "mixamorig1:Hips" -> "mixamorig" (namespace without trailing digits), "" without one.
std::string name_prefix(const std::string& name) {
    const std::size_t cut = name.find_last_of(":|");
    if (cut == std::string::npos) return "";
    std::string p = name.substr(0, cut);
    while (!p.empty() && std::isdigit(static_cast<unsigned char>(p.back()))) p.pop_back();
    std::transform(p.begin(), p.end(), p.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return p;
}

std::vector<std::string> text_list(const nlohmann::json& j, const std::string& origin, const std::string& what) {
    if (j.is_string()) return {j.get<std::string>()};
    if (!j.is_array()) throw ParseError(origin, "", what + ": expected a name or a list of names");
    std::vector<std::string> out;
    for (const auto& e : j) {
        if (!e.is_string()) throw ParseError(origin, "", what + ": expected names (strings)");
        out.push_back(e.get<std::string>());
    }
    return out;
}

nlohmann::json parse_json(const std::string& text, const std::string& origin) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw ParseError(origin, at_byte(static_cast<long long>(e.byte)), "malformed JSON: " + std::string(e.what()));
    }
}

}  // namespace

const std::vector<std::string>& canonical_joint_names() {
    static const std::vector<std::string> names{
        "pelvis",     "spine",      "chest",   "neck",    "head",       "l_clavicle", "l_shoulder",
        "l_elbow",    "l_wrist",    "r_clavicle", "r_shoulder", "r_elbow", "r_wrist", "l_hip",
        "l_knee",     "l_ankle",    "l_toe",   "r_hip",   "r_knee",     "r_ankle",    "r_toe"};
    return names;
}

NameMap parse_name_map(const std::string& text, const std::string& origin) {
    const nlohmann::json j = parse_json(text, origin);
    if (!j.is_object() || !j.contains("joints") || !j["joints"].is_object())
        throw ParseError(origin, "", "expected an object with \"joints\": {canonical name: [names]}");
    NameMap map;
    map.name = j.value("name", fs::path(origin).stem().string());
    map.description = j.value("description", "");
    if (j.contains("prefixes")) map.prefixes = text_list(j["prefixes"], origin, "prefixes");
    const auto& known = canonical_joint_names();
    for (const auto& [canonical, names] : j["joints"].items()) {
        if (std::find(known.begin(), known.end(), canonical) == known.end())
            throw ParseError(origin, "", "unknown canonical joint \"" + canonical + "\" (huecap knows pelvis, "
                                         "spine, chest, neck, head, l_/r_ clavicle shoulder elbow wrist hip knee ankle toe)");
        map.joints[canonical] = text_list(names, origin, canonical);
    }
    return map;
}

NameMap read_name_map(const fs::path& path) { return parse_name_map(read_file(path), path.string()); }

fs::path name_maps_dir() {
    return skeletons_dir() / "maps";
}

std::vector<NameMap> builtin_name_maps() {
    const fs::path dir = name_maps_dir();
    if (!fs::is_directory(dir))
        throw Error("joint name maps not found in " + dir.string() + " (set HUECAP_SKELETONS to the skeletons folder)");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<NameMap> maps;
    for (const auto& f : files) maps.push_back(read_name_map(f));
    return maps;
}

std::map<std::string, int> match_joints(const Skeleton& skeleton, const NameMap& map) {
    std::map<std::string, int> by_short;
    for (int j = 0; j < skeleton.joint_count(); ++j) by_short.emplace(short_name(skeleton.joints[j].name), j);
    std::map<std::string, int> out;
    std::set<int> taken;
    for (const auto& canonical : canonical_joint_names()) {
        auto it = map.joints.find(canonical);
        if (it == map.joints.end()) continue;
        for (const auto& alternative : it->second) {
            auto found = by_short.find(short_name(alternative));
            if (found != by_short.end() && taken.insert(found->second).second) {
                out[canonical] = found->second;
                break;
            }
        }
    }
    return out;
}

int name_map_score(const Skeleton& skeleton, const NameMap& map) {
    int score = static_cast<int>(match_joints(skeleton, map).size());
    for (const auto& prefix : map.prefixes) {
        const std::string p = short_name(prefix);
        const bool uses = std::any_of(skeleton.joints.begin(), skeleton.joints.end(),
                                      [&](const Joint& j) { return name_prefix(j.name) == p; });
        if (uses) score += 100;
    }
    return score;
}

const NameMap& detect_name_map(const Skeleton& skeleton, const std::vector<NameMap>& maps) {
    const NameMap* best = nullptr;
    int best_score = 0;
    for (const auto& m : maps)
        if (const int s = name_map_score(skeleton, m); s > best_score) best = &m, best_score = s;
    if (!best || match_joints(skeleton, *best).size() < 4) {
        std::string names;
        for (int j = 0; j < std::min(skeleton.joint_count(), 8); ++j) names += (j ? ", " : "") + skeleton.joints[j].name;
        throw Error("no joint name map fits this skeleton (joints " + names +
                    (skeleton.joint_count() > 8 ? ", ..." : "") +
                    "): give one with --map (see skeletons/maps/README.md)");
    }
    return *best;
}

int JointPairing::mapped_count() const {
    return static_cast<int>(std::count_if(source_of_target.begin(), source_of_target.end(), [](int s) { return s >= 0; }));
}

JointPairing pair_joints(const Skeleton& source, const Skeleton& target, const std::vector<NameMap>& maps) {
    const NameMap& sm = detect_name_map(source, maps);
    const NameMap& tm = detect_name_map(target, maps);
    const auto s = match_joints(source, sm);
    const auto t = match_joints(target, tm);
    JointPairing out;
    out.source_scheme = sm.name;
    out.target_scheme = tm.name;
    out.source_of_target.assign(target.joint_count(), -1);
    for (const auto& [canonical, tj] : t)
        if (auto it = s.find(canonical); it != s.end()) {
            out.source_of_target[tj] = it->second;
            out.canonical[canonical] = {it->second, tj};
        }
    return out;
}

JointPairing pair_joints(const Skeleton& source, const Skeleton& target,
                         const std::map<std::string, std::string>& pairs) {
    JointPairing out;
    out.source_scheme = out.target_scheme = "explicit";
    out.source_of_target.assign(target.joint_count(), -1);
    for (const auto& [s, t] : pairs) {
        const int si = source.find(s), ti = target.find(t);
        if (si < 0) throw Error("joint map: the source skeleton has no joint '" + s + "'");
        if (ti < 0) throw Error("joint map: the target rig has no joint '" + t + "'");
        out.source_of_target[ti] = si;
    }
    // Canonical roles still help (leg length, feet): take them from the best-fitting maps.
    try {
        const auto maps = builtin_name_maps();
        const auto sc = match_joints(source, detect_name_map(source, maps));
        const auto tc = match_joints(target, detect_name_map(target, maps));
        for (const auto& [canonical, tj] : tc)
            if (auto it = sc.find(canonical); it != sc.end() && out.source_of_target[tj] == it->second)
                out.canonical[canonical] = {it->second, tj};
    } catch (const Error&) {
        // No scheme fits: retargeting falls back to the rest heights for scale.
    }
    return out;
}

JointPairing pair_joints_with_map_file(const Skeleton& source, const Skeleton& target, const fs::path& map_file) {
    const std::string text = read_file(map_file);
    const nlohmann::json j = parse_json(text, map_file.string());
    if (j.is_object() && j.contains("pairs")) {
        if (!j["pairs"].is_object())
            throw ParseError(map_file.string(), "", "\"pairs\" must be an object {source joint: target joint}");
        std::map<std::string, std::string> pairs;
        for (const auto& [s, t] : j["pairs"].items()) {
            if (!t.is_string()) throw ParseError(map_file.string(), "", "pairs." + s + ": expected a joint name");
            pairs[s] = t.get<std::string>();
        }
        return pair_joints(source, target, pairs);
    }
    std::vector<NameMap> maps{parse_name_map(text, map_file.string())};
    for (auto& m : builtin_name_maps()) maps.push_back(std::move(m));
    return pair_joints(source, target, maps);
}

}  // namespace huecap
