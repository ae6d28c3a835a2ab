#pragma once
// The test rigs Blender makes (scripts/blender_make_rigs.py), once per test executable, and
// what Blender reports about them: bone names and world bone heads in huecap's axes.
// Header-only: each tests/import/test_*.cpp is its own executable.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace huecap::test {

struct BlenderArmature {
    std::string object;
    std::vector<std::string> bones;
    std::vector<std::string> parents;                    // "" for a root bone
    std::vector<Eigen::Vector3d> rest;                   // huecap axes, Blender units
    std::map<int, std::vector<Eigen::Vector3d>> frames;  // Blender frame -> bone heads
    int find(const std::string& bone) const {
        for (std::size_t i = 0; i < bones.size(); ++i)
            if (bones[i] == bone) return static_cast<int>(i);
        return -1;
    }
};

struct BlenderReport {
    double fps = 0;
    int frame_start = 0, frame_end = 0;  // only in "dump" reports
    std::vector<BlenderArmature> armatures;
};

inline bool blender_available() {
    return run_command("command -v blender >/dev/null").exit_code == 0;
}

inline std::string blender_command(const std::string& script_args) {
    return "blender -b --factory-startup --python " +
           shell_quote((scripts_dir() / "blender_make_rigs.py").string()) + " -- " + script_args;
}

// Runs Blender once; returns the folder with motion.fbx/.glb, character.fbx/.glb, truth.json,
// or nullopt with `why` set.
inline std::optional<std::filesystem::path> make_blender_rigs(const std::string& what, std::string& why) {
    if (!blender_available()) {
        why = "blender is not installed (scripts/setup.sh installs it): Blender-made rigs skipped";
        return std::nullopt;
    }
    const auto bvh = shared_data_dir() ? *shared_data_dir() / "bvh/cmu_131_01.bvh" : std::filesystem::path();
    if (what != "character" && !std::filesystem::exists(bvh)) {
        why = "shared data not found (bvh/cmu_131_01.bvh): set HUECAP_DATA";
        return std::nullopt;
    }
    const auto dir = scratch_dir("blender_rigs_" + what);
    std::string args = "make " + shell_quote(dir.string()) + " --what " + what;
    if (what != "character") args += " --bvh " + shell_quote(bvh.string()) + " --frames 240";
    const auto r = run_command(blender_command(args));
    if (r.exit_code != 0 || !std::filesystem::exists(dir / "truth.json")) {
        why = "blender_make_rigs.py failed (exit " + std::to_string(r.exit_code) + "):\n" + r.output;
        return std::nullopt;
    }
    return dir;
}

inline Eigen::Vector3d json_point(const nlohmann::json& p) {
    return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
}

inline BlenderReport read_blender_report(const std::filesystem::path& file, const std::string& key) {
    std::ifstream in(file);
    const nlohmann::json all = nlohmann::json::parse(in);
    const nlohmann::json& j = all.at(key);
    BlenderReport r;
    r.fps = j.at("fps").get<double>();
    r.frame_start = j.value("frame_start", 0);
    r.frame_end = j.value("frame_end", 0);
    for (const auto& a : j.at("armatures")) {
        BlenderArmature arm;
        arm.object = a.at("object").get<std::string>();
        arm.bones = a.at("bones").get<std::vector<std::string>>();
        arm.parents = a.at("parents").get<std::vector<std::string>>();
        for (const auto& p : a.at("rest")) arm.rest.push_back(json_point(p));
        for (const auto& [frame, points] : a.at("frames").items()) {
            auto& v = arm.frames[std::stoi(frame)];
            for (const auto& p : points) v.push_back(json_point(p));
        }
        r.armatures.push_back(std::move(arm));
    }
    return r;
}

}  // namespace huecap::test
