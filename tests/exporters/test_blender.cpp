// Blender 3.4 headless imports the BVH and glTF files huecap writes, with its importers'
// defaults; the world positions of the joints it shows at several frames must match huecap's
// forward kinematics within 1 mm, after Blender's axis conversion (huecap's Y-up (x, y, z) is
// Blender's Z-up (x, -z, y)) and the file's length unit. Bones are matched by name.
// Skips with a message when Blender is not installed. Four Blender runs in all (~2-4 s each).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

#include "clip_fixtures.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

constexpr double kToleranceM = 1e-3;

bool have_blender() { return test::run_command("command -v blender").exit_code == 0; }

#define HUECAP_REQUIRE_BLENDER()                                                            \
    if (!have_blender())                                                                    \
    GTEST_SKIP() << "blender is not installed (Debian package 'blender', see scripts/setup.sh): " \
                    "Blender import checks skipped"

std::string frame_list(const std::vector<int>& frames) {
    std::string s;
    for (int f : frames) s += (s.empty() ? "" : ",") + std::to_string(f);
    return s;
}

// Runs scripts/blender_joints.py on `file` and returns its JSON report.
nlohmann::json blender_heads(const fs::path& file, const std::vector<int>& frames) {
    const fs::path out = fs::path(file).replace_extension(file.extension().string() + ".blender.json");
    const std::string cmd = "blender -b --factory-startup --python " +
                            test::shell_quote((test::scripts_dir() / "blender_joints.py").string()) + " -- " +
                            test::shell_quote(file.string()) + " " + test::shell_quote(out.string()) +
                            " --frames " + frame_list(frames);
    const auto result = test::run_command(cmd);
    EXPECT_EQ(result.exit_code, 0) << cmd << "\n" << result.output;
    if (result.exit_code != 0 || !fs::exists(out)) return {};
    return nlohmann::json::parse(read_file(out));
}

struct Match {
    double max_error_m = 0;
    int compared = 0;  // joint positions compared
};

// Compares Blender's heads with forward kinematics: every joint (and, for glTF, every End Site
// bone "<joint>_End") must be there. metres_per_blender_unit: 1 for metre files, 0.01 for cm.
Match compare(const nlohmann::json& report, const Clip& clip, const std::vector<int>& frames,
              double metres_per_blender_unit, bool end_site_bones) {
    Match m;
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
            // Blender Z-up (x, y, z) is huecap Y-up (x, z, -y).
            const Eigen::Vector3d got = metres_per_blender_unit * Eigen::Vector3d(h[0], h[2], -h[1].get<double>());
            const double e = (got - expected).norm();
            m.max_error_m = std::max(m.max_error_m, e);
            ++m.compared;
            EXPECT_LT(e, kToleranceM) << name << " at frame " << f << ": Blender " << got.transpose()
                                      << ", huecap " << expected.transpose();
        };
        for (int j = 0; j < clip.joint_count(); ++j) {
            const Joint& joint = clip.skeleton.joints[j];
            check(joint.name, world[j].translation());
            if (end_site_bones && joint.end_site) check(joint.name + "_End", world[j] * *joint.end_site);
        }
    }
    return m;
}

void report_match(const std::string& what, const Match& m) {
    std::printf("[ blender  ] %s: %d joint positions, max error %.4f mm\n", what.c_str(), m.compared,
                1000 * m.max_error_m);
}

Clip cmu_or_mixed(std::string& name) {
    const auto data = test::shared_data_dir();
    if (data && fs::exists(*data / "bvh/cmu_131_01.bvh")) {
        BvhReadOptions o;
        o.scale = *metres_per_unit("cmu");
        name = "cmu_131_01";
        return read_bvh(*data / "bvh/cmu_131_01.bvh", o);
    }
    std::printf("[ blender  ] shared data not found: the CMU walk is replaced by a built-in clip\n");
    name = "mixed";
    return test::make_mixed_clip(60, 120.0);
}

// The CMU walk (31 joints, 994 frames at 120 Hz, mixed ZYX / ZXY orders) as BVH in metres and
// as GLB with its body.
TEST(Blender, ImportsTheCmuWalkAsBvhAndGlb) {
    HUECAP_REQUIRE_BLENDER();
    std::string name;
    const Clip clip = cmu_or_mixed(name);
    const fs::path dir = test::scratch_dir("blender_cmu");
    std::vector<int> frames{0, 1, clip.frame_count() / 4, clip.frame_count() / 2, clip.frame_count() - 1};

    write_bvh(clip, dir / (name + ".bvh"));
    const Match bvh = compare(blender_heads(dir / (name + ".bvh"), frames), clip, frames, 1.0, false);
    report_match(name + ".bvh (m)", bvh);
    EXPECT_EQ(bvh.compared, clip.joint_count() * static_cast<int>(frames.size()));

    write_gltf(clip, dir / (name + ".glb"));
    const Match glb = compare(blender_heads(dir / (name + ".glb"), frames), clip, frames, 1.0, true);
    report_match(name + ".glb (body)", glb);
    int ends = 0;
    for (const Joint& j : clip.skeleton.joints) ends += j.end_site ? 1 : 0;
    EXPECT_EQ(glb.compared, (clip.joint_count() + ends) * static_cast<int>(frames.size()));
}

// A clip with every awkward feature (XYZ, YXZ, ZYX, ZXY orders, a non-root joint with position
// channels, a zero-length joint, sign-flipping quaternions): BVH in centimetres (Blender's
// importer keeps the file's numbers, so one Blender unit is 1 cm) and .gltf without a body.
TEST(Blender, ImportsMixedOrdersCentimetreBvhAndGltfWithoutBody) {
    HUECAP_REQUIRE_BLENDER();
    const Clip clip = test::make_mixed_clip(48, 30.0);
    const fs::path dir = test::scratch_dir("blender_mixed");
    const std::vector<int> frames{0, 1, 13, 30, 47};

    BvhWriteOptions cm;
    cm.units = LengthUnit::Centimetre;
    write_bvh(clip, dir / "mixed_cm.bvh", cm);
    const Match bvh = compare(blender_heads(dir / "mixed_cm.bvh", frames), clip, frames, 0.01, false);
    report_match("mixed_cm.bvh (cm)", bvh);

    GltfWriteOptions none;
    none.mesh = false;
    write_gltf(clip, dir / "mixed_none.gltf", none);
    const Match gltf = compare(blender_heads(dir / "mixed_none.gltf", frames), clip, frames, 1.0, true);
    report_match("mixed_none.gltf (no body)", gltf);
}

}  // namespace
}  // namespace huecap
