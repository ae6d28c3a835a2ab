#pragma once
// Where Blender's importer puts every joint of a BVH or glTF file (scripts/blender_joints.py,
// headless), compared with huecap's forward kinematics: the check behind every "Blender imports
// it" test. Blender is Z up: its (x, y, z) is huecap's Y-up (x, z, -y).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "huecap/atomic_file.hpp"
#include "huecap/clip.hpp"
#include "support/test_support.hpp"

namespace huecap::test {

inline bool have_blender() { return run_command("command -v blender").exit_code == 0; }

// Skips the current test with a visible message when Blender is not installed; `what` names
// the checks skipped.
#define HUECAP_REQUIRE_BLENDER(what)                                                              \
    if (!huecap::test::have_blender())                                                            \
    GTEST_SKIP() << "blender is not installed (Debian package 'blender', see scripts/setup.sh): " \
                 << what << " skipped"

// Runs scripts/blender_joints.py on `files` at `frames` in one Blender process and returns one
// JSON report per file (empty, with a test failure, when Blender fails). `meshes` adds the
// mesh objects to each report (the script's --meshes).
inline std::vector<nlohmann::json> blender_reports(const std::vector<std::filesystem::path>& files,
                                                   const std::vector<int>& frames, bool meshes = false) {
    std::string list;
    for (int f : frames) list += (list.empty() ? "" : ",") + std::to_string(f);
    if (files.empty()) return {};
    const std::filesystem::path out = std::filesystem::path(files[0].string() + ".blender.json");
    std::string cmd = "blender -b --factory-startup --python " +
                      shell_quote((scripts_dir() / "blender_joints.py").string()) + " --";
    for (const auto& f : files) cmd += " " + shell_quote(f.string());
    cmd += " " + shell_quote(out.string()) + " --frames " + list + (meshes ? " --meshes" : "");
    const auto result = run_command(cmd);
    EXPECT_EQ(result.exit_code, 0) << cmd << "\n" << result.output;
    if (result.exit_code != 0 || !std::filesystem::exists(out)) return {};
    const nlohmann::json report = nlohmann::json::parse(read_file(out));
    if (files.size() == 1) return {report};
    return report.at("reports").get<std::vector<nlohmann::json>>();
}

// Runs scripts/blender_joints.py on `file` at `frames` and returns its JSON report (null, with a
// test failure, when Blender fails).
inline nlohmann::json blender_heads(const std::filesystem::path& file, const std::vector<int>& frames) {
    const auto reports = blender_reports({file}, frames);
    return reports.empty() ? nlohmann::json() : reports[0];
}

struct BlenderMatch {
    double max_error_m = 0;
    int compared = 0;  // joint positions compared
};

// Compares Blender's heads with forward kinematics: every joint (and, with `end_site_bones`, every
// End Site bone "<joint>_End", as glTF files carry them) must be there, each within 1 mm.
// metres_per_blender_unit: 1 for metre files, 0.01 for centimetre BVH.
inline BlenderMatch compare_with_blender(const nlohmann::json& report, const Clip& clip, const std::vector<int>& frames,
                                         double metres_per_blender_unit = 1.0, bool end_site_bones = false) {
    constexpr double kToleranceM = 1e-3;
    BlenderMatch m;
    if (report.is_null()) {
        ADD_FAILURE() << "no Blender report";
        return m;
    }
    EXPECT_EQ(report["frames"].size(), frames.size());
    for (const auto& fr : report["frames"]) {
        const int f = fr["frame"];
        const auto& heads = fr["heads"];
        std::vector<Eigen::Isometry3d> world;
        world_transforms(clip, f, world);
        auto check = [&](const std::string& name, const Eigen::Vector3d& expected) {
            if (!heads.contains(name)) {
                ADD_FAILURE() << "Blender has no bone " << name;
                return;
            }
            const auto& h = heads[name];
            const Eigen::Vector3d got = metres_per_blender_unit * Eigen::Vector3d(h[0], h[2], -h[1].get<double>());
            const double e = (got - expected).norm();
            m.max_error_m = std::max(m.max_error_m, e);
            ++m.compared;
            EXPECT_LT(e, kToleranceM) << name << " at frame " << f << ": Blender " << got.transpose() << ", huecap "
                                      << expected.transpose();
        };
        for (int j = 0; j < clip.joint_count(); ++j) {
            const Joint& joint = clip.skeleton.joints[j];
            check(joint.name, world[j].translation());
            if (end_site_bones && joint.end_site) check(joint.name + "_End", world[j] * *joint.end_site);
        }
    }
    return m;
}

}  // namespace huecap::test
