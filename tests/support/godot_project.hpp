#pragma once
// Godot 3 (Debian's godot3, headless under xvfb-run) as the game engine of the tests: one
// project folder per test run collects every GLB and FBX to check, Godot imports them all in one
// editor run (scripts/godot_import.sh, which ends the editor once they are imported), then scripts/godot_check.gd loads each imported scene and reports its animation
// (length, tracks, key spacing), meshes and joint positions at the asked times.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "huecap/atomic_file.hpp"
#include "support/test_support.hpp"

namespace huecap::test {

inline bool have_godot() { return run_command("command -v godot3 && command -v xvfb-run").exit_code == 0; }

class GodotProject {
public:
    explicit GodotProject(const std::string& name) : dir_(scratch_dir(name)) {
        write_file_atomically(dir_ / "project.godot", "config_version=4\n\n[application]\nconfig/name=\"huecap import check\"\n");
    }

    // Copies `file` into the project. Godot's importer resamples FBX animation at `rate` and
    // keeps every key (its optimizer off), so the keys sit where the take's frames are.
    void add(const std::filesystem::path& file, double rate, const std::vector<double>& times,
             const std::vector<std::string>& joints) {
        const std::string name = file.filename().string();
        std::filesystem::copy_file(file, dir_ / name, std::filesystem::copy_options::overwrite_existing);
        write_file_atomically(dir_ / (name + ".import"),
                              "[remap]\n\nimporter=\"scene\"\ntype=\"PackedScene\"\n\n[params]\n\n"
                              "animation/fps=" + std::to_string(rate) +
                                  "\nanimation/optimizer/enabled=false\nmaterials/location=0\n");
        requests_.push_back({{"file", name}, {"times", times}, {"joints", joints}});
    }

    // Imports everything and checks it; results by file name. `started` is false (with the log
    // in `log`) when Godot could not start or import at all, so the caller can skip.
    std::map<std::string, nlohmann::json> run(bool& started, std::string& log) {
        write_file_atomically(dir_ / "requests.json", nlohmann::json(requests_).dump());
        std::filesystem::copy_file(scripts_dir() / "godot_check.gd", dir_ / "godot_check.gd",
                                   std::filesystem::copy_options::overwrite_existing);
        const std::string project = shell_quote(dir_.string());
        // The editor's --quit can hang after importing (under load): the script ends it once
        // every file is imported.
        std::string files;
        for (const auto& r : requests_) files += " " + shell_quote(r["file"].get<std::string>());
        const auto imported = run_command(shell_quote((scripts_dir() / "godot_import.sh").string()) + " " + project + files);
        log = imported.output.size() > 4000 ? imported.output.substr(imported.output.size() - 4000) : imported.output;
        started = std::filesystem::exists(dir_ / ".import");
        std::map<std::string, nlohmann::json> out;
        if (!started) return out;
        EXPECT_EQ(imported.exit_code, 0) << "Godot did not import every file:\n" << log;
        const auto checked = run_command("timeout 300 xvfb-run -a godot3 --no-window --path " + project + " -s godot_check.gd");
        EXPECT_EQ(checked.exit_code, 0) << checked.output;
        if (!std::filesystem::exists(dir_ / "results.json")) {
            ADD_FAILURE() << "godot_check.gd wrote no results:\n" << checked.output;
            return out;
        }
        for (const auto& r : nlohmann::json::parse(read_file(dir_ / "results.json"))) out[r["file"]] = r;
        return out;
    }

    const std::filesystem::path& dir() const { return dir_; }

private:
    std::filesystem::path dir_;
    std::vector<nlohmann::json> requests_;
};

}  // namespace huecap::test
