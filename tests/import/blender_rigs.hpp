#pragma once
// The test rigs Blender makes (scripts/blender_make_rigs.py), once per test executable, and
// what Blender reports about them: bone names and world bone heads in huecap's axes.
// Header-only: each tests/import/test_*.cpp is its own executable.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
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

// A stamp of the inputs a cached result was made from (file sizes and modification times), so
// that CTest, which runs each test in its own process, runs Blender once, not once per test.
inline std::string inputs_stamp(const std::vector<std::filesystem::path>& inputs) {
    std::string stamp;
    for (const auto& f : inputs) {
        std::error_code ec;
        const auto t = std::filesystem::last_write_time(f, ec);
        const auto size = std::filesystem::file_size(f, ec);
        stamp += f.string() + " " + std::to_string(ec ? 0 : static_cast<long long>(t.time_since_epoch().count())) + " " +
                 std::to_string(ec ? 0 : size) + "\n";
    }
    return stamp;
}

// The folder `name` under the build tree's Testing/, made by `make` (which fills the folder it
// is given) unless a folder made from the same inputs is already there. Made in a temporary
// folder and renamed into place, so parallel test processes never see half of it.
inline std::optional<std::filesystem::path> cached_folder(const std::string& name,
                                                          const std::vector<std::filesystem::path>& inputs,
                                                          const std::function<bool(const std::filesystem::path&)>& make) {
    namespace fs = std::filesystem;
    const char* build = std::getenv("HUECAP_BUILD_DIR");
    const fs::path root = fs::path(build && *build ? build : fs::temp_directory_path().string()) / "Testing" / "cache";
    const fs::path dir = root / name;
    const std::string stamp = inputs_stamp(inputs);
    auto stamped = [&](const fs::path& d) {
        std::ifstream in(d / "inputs.stamp");
        const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return s == stamp;
    };
    if (stamped(dir)) return dir;
    const fs::path tmp = root / (name + ".tmp" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    if (!make(tmp)) {
        fs::remove_all(tmp);
        return std::nullopt;
    }
    std::ofstream(tmp / "inputs.stamp") << stamp;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::rename(tmp, dir, ec);
    if (ec) fs::remove_all(tmp);  // another process got there first
    return stamped(dir) ? std::optional<fs::path>(dir) : std::nullopt;
}

// Runs Blender (once for all test processes while the script and data stay the same); returns
// the folder with motion.fbx/.glb/.dae, character.fbx/.glb/.dae, truth.json, or nullopt with
// `why` set. `what`: "all", "motion" or "character".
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
    const auto script = scripts_dir() / "blender_make_rigs.py";
    std::vector<std::filesystem::path> inputs{script};
    if (what != "character") inputs.push_back(bvh);
    return cached_folder("blender_rigs_" + what, inputs, [&](const std::filesystem::path& dir) {
        std::string args = "make " + shell_quote(dir.string()) + " --what " + what;
        if (what != "character") args += " --bvh " + shell_quote(bvh.string()) + " --frames 240";
        const auto r = run_command(blender_command(args));
        if (r.exit_code != 0 || !std::filesystem::exists(dir / "truth.json")) {
            why = "blender_make_rigs.py failed (exit " + std::to_string(r.exit_code) + "):\n" + r.output;
            return false;
        }
        return true;
    });
}

// Largest distance between our world joint positions and Blender's bone heads, over the frames
// Blender reported (Blender frame f is clip frame f - first_blender_frame).
inline double worst_frame_error(const Clip& clip, const BlenderArmature& blender, int first_blender_frame,
                         std::string& where) {
    double worst = 0;
    for (const auto& [frame, heads] : blender.frames) {
        const int f = frame - first_blender_frame;
        if (f < 0 || f >= clip.frame_count()) {
            where = "frame " + std::to_string(frame) + " outside the clip";
            return INFINITY;
        }
        const auto p = world_positions(clip, f);
        for (int j = 0; j < clip.joint_count(); ++j) {
            const int b = blender.find(clip.skeleton.joints[j].name);
            if (b < 0) continue;
            const double e = (p[j] - heads[b]).norm();
            if (e > worst) {
                worst = e;
                where = clip.skeleton.joints[j].name + " at Blender frame " + std::to_string(frame);
            }
        }
    }
    return worst;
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
