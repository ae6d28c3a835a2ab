#include "huecap/io/name_map.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <mutex>
#include <set>

#include "huecap/atomic_file.hpp"
#include "huecap/data_folder.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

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

std::string joint_name_key(std::string_view name) {
    const std::size_t cut = name.find_last_of(":|");
    if (cut != std::string_view::npos) name.remove_prefix(cut + 1);
    std::string out;
    out.reserve(name.size());
    for (char c : name)
        if (std::isalnum(static_cast<unsigned char>(c)))
            out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    return out;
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

fs::path name_maps_dir() { return skeletons_dir() / "maps"; }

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

const std::vector<NameMap>& shipped_name_maps() {
    static std::mutex mutex;
    static std::map<fs::path, std::vector<NameMap>> by_dir;  // never erased: references stay valid
    const std::lock_guard<std::mutex> lock(mutex);
    const fs::path dir = name_maps_dir();
    auto it = by_dir.find(dir);
    if (it == by_dir.end()) it = by_dir.emplace(dir, builtin_name_maps()).first;
    return it->second;
}

std::map<std::string, int> match_joints(const Skeleton& skeleton, const NameMap& map) {
    std::map<std::string, int> by_key;
    for (int j = 0; j < skeleton.joint_count(); ++j) by_key.emplace(joint_name_key(skeleton.joints[j].name), j);
    std::map<std::string, int> out;
    std::set<int> taken;
    for (const auto& canonical : canonical_joint_names()) {
        auto it = map.joints.find(canonical);
        if (it == map.joints.end()) continue;
        for (const auto& alternative : it->second) {
            auto found = by_key.find(joint_name_key(alternative));
            if (found != by_key.end() && taken.insert(found->second).second) {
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
        const std::string p = name_prefix(prefix + ":");  // compared as the namespace it is
        const bool uses = std::any_of(skeleton.joints.begin(), skeleton.joints.end(),
                                      [&](const Joint& j) { return name_prefix(j.name) == p; });
        if (uses) score += 100;
    }
    return score;
}

std::vector<const NameMap*> name_maps_by_fit(const Skeleton& skeleton, const std::vector<NameMap>& maps) {
    std::vector<std::pair<int, const NameMap*>> scored;
    for (const auto& m : maps)
        if (const int s = name_map_score(skeleton, m); s > 0) scored.emplace_back(s, &m);
    std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<const NameMap*> out;
    for (const auto& [score, m] : scored) out.push_back(m);
    return out;
}

const NameMap& detect_name_map(const Skeleton& skeleton, const std::vector<NameMap>& maps) {
    const auto fits = name_maps_by_fit(skeleton, maps);
    if (fits.empty() || match_joints(skeleton, *fits.front()).size() < 4) {
        std::string names;
        for (int j = 0; j < std::min(skeleton.joint_count(), 8); ++j) names += (j ? ", " : "") + skeleton.joints[j].name;
        throw Error("no joint name map fits this skeleton (joints " + names +
                    (skeleton.joint_count() > 8 ? ", ..." : "") +
                    "): give one with --map (see skeletons/maps/README.md)");
    }
    return *fits.front();
}

}  // namespace huecap
