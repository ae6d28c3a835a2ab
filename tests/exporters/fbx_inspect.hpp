#pragma once
// Reading back the FBX files huecap writes, with readers huecap does not own: Blender's own
// binary FBX parser (io_scene_fbx/fbx2json.py, which checks every end offset and null record)
// for the records, and the huecap executable's assimp import for the motion.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "huecap/atomic_file.hpp"
#include "support/test_support.hpp"

namespace huecap::test {

inline const std::filesystem::path kFbx2Json = "/usr/share/blender/scripts/addons/io_scene_fbx/fbx2json.py";

inline bool have_fbx2json() { return std::filesystem::exists(kFbx2Json); }

// The file's records as fbx2json gives them: [name, [values], "types", [children]] each.
inline nlohmann::json fbx_records(const std::filesystem::path& fbx) {
    const std::filesystem::path json = std::filesystem::path(fbx).replace_extension(".json");
    const auto r = run_command("python3 " + shell_quote(kFbx2Json.string()) + " " + shell_quote(fbx.string()));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (r.exit_code != 0 || !std::filesystem::exists(json)) return nlohmann::json::array();
    return nlohmann::json::parse(read_file(json));
}

// Records named `name` among `list`'s (a records array).
inline std::vector<nlohmann::json> fbx_find(const nlohmann::json& list, const std::string& name) {
    std::vector<nlohmann::json> out;
    for (const auto& r : list)
        if (r[0] == name) out.push_back(r);
    return out;
}

inline nlohmann::json fbx_first(const nlohmann::json& list, const std::string& name) {
    auto all = fbx_find(list, name);
    EXPECT_FALSE(all.empty()) << "no FBX record " << name;
    return all.empty() ? nlohmann::json::array({"", {}, "", nlohmann::json::array()}) : all[0];
}

// The first value of the Properties70 entry `name` of `record`.
inline nlohmann::json fbx_property(const nlohmann::json& record, const std::string& name) {
    const nlohmann::json props = fbx_first(record[3], "Properties70");
    for (const auto& p : props[3])
        if (p[1][0] == name) return p[1].size() > 4 ? p[1][4] : nlohmann::json();
    ADD_FAILURE() << "no property " << name;
    return {};
}

}  // namespace huecap::test
