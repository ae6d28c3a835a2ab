#include "huecap/import/joint_pairing.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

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
    // A scheme is parsed (and its errors reported) by parse_name_map; only pairs are read here.
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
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
