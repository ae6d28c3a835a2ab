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
#include "support/blender_joints.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

void report_match(const std::string& what, const test::BlenderMatch& m) {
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
    HUECAP_REQUIRE_BLENDER("Blender import checks");
    std::string name;
    const Clip clip = cmu_or_mixed(name);
    const fs::path dir = test::scratch_dir("blender_cmu");
    std::vector<int> frames{0, 1, clip.frame_count() / 4, clip.frame_count() / 2, clip.frame_count() - 1};

    write_bvh(clip, dir / (name + ".bvh"));
    const test::BlenderMatch bvh = test::compare_with_blender(test::blender_heads(dir / (name + ".bvh"), frames), clip, frames, 1.0, false);
    report_match(name + ".bvh (m)", bvh);
    EXPECT_EQ(bvh.compared, clip.joint_count() * static_cast<int>(frames.size()));

    write_gltf(clip, dir / (name + ".glb"));
    const test::BlenderMatch glb = test::compare_with_blender(test::blender_heads(dir / (name + ".glb"), frames), clip, frames, 1.0, true);
    report_match(name + ".glb (body)", glb);
    int ends = 0;
    for (const Joint& j : clip.skeleton.joints) ends += j.end_site ? 1 : 0;
    EXPECT_EQ(glb.compared, (clip.joint_count() + ends) * static_cast<int>(frames.size()));
}

// A clip with every awkward feature (XYZ, YXZ, ZYX, ZXY orders, a non-root joint with position
// channels, a zero-length joint, sign-flipping quaternions): BVH in centimetres (Blender's
// importer keeps the file's numbers, so one Blender unit is 1 cm) and .gltf without a body.
TEST(Blender, ImportsMixedOrdersCentimetreBvhAndGltfWithoutBody) {
    HUECAP_REQUIRE_BLENDER("Blender import checks");
    const Clip clip = test::make_mixed_clip(48, 30.0);
    const fs::path dir = test::scratch_dir("blender_mixed");
    const std::vector<int> frames{0, 1, 13, 30, 47};

    BvhWriteOptions cm;
    cm.units = LengthUnit::Centimetre;
    write_bvh(clip, dir / "mixed_cm.bvh", cm);
    const test::BlenderMatch bvh = test::compare_with_blender(test::blender_heads(dir / "mixed_cm.bvh", frames), clip, frames, 0.01, false);
    report_match("mixed_cm.bvh (cm)", bvh);

    GltfWriteOptions none;
    none.mesh = false;
    write_gltf(clip, dir / "mixed_none.gltf", none);
    const test::BlenderMatch gltf = test::compare_with_blender(test::blender_heads(dir / "mixed_none.gltf", frames), clip, frames, 1.0, true);
    report_match("mixed_none.gltf (no body)", gltf);
}

}  // namespace
}  // namespace huecap
