// A game engine reads what huecap writes: Godot 3.2 (headless) imports GLB and FBX files of
// built-in, real (CMU at 120 fps, Bandai-Namco at 30 fps, a few seconds each) and solved
// (`huecap solve` on paper15 markers) takes and the CMU walk onto the Blender-made character
// (`huecap convert --onto`), all in one project and one import run. Each must give one
// animation of (frames - 1) / rate seconds with keys one frame apart, one track per animated
// joint, the body mesh skinned in GLB files and the character's mesh skinned in both of its
// files, and every joint at three frames within 1 mm of huecap's forward kinematics. Skipped
// with a message where Godot cannot start.
// About 30-60 s (two Godot runs).
#include <cstdio>

#include "clip_fixtures.hpp"
#include "import/blender_rigs.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/fbx_writer.hpp"
#include "huecap/exporters/gltf_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/units.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "solve/synthetic_take.hpp"
#include "support/godot_project.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

struct Take {
    std::string name;
    Clip clip;
    bool character = false;  // written with --onto's skinned character mesh
};

std::vector<int> three_frames(const Clip& clip) { return {0, clip.frame_count() / 2, clip.frame_count() - 1}; }

TEST(Godot, ImportsEveryGlbAndFbxWithTheirAnimationAndJoints) {
    if (!test::have_godot())
        GTEST_SKIP() << "godot3 or xvfb-run is not installed (Debian packages godot3, xvfb, xauth; see scripts/setup.sh): "
                        "Godot import checks skipped";
    const fs::path dir = test::scratch_dir("godot_files");
    std::vector<Take> takes{{"mixed", test::make_mixed_clip(48, 30.0)}};
    const auto data = test::shared_data_dir();
    const bool have_data = data && fs::exists(*data / "bvh/cmu_131_01.bvh");
    if (have_data) {
        BvhReadOptions cmu;
        cmu.scale = *metres_per_unit("cmu");
        takes.push_back({"cmu_131_01", test::first_frames(read_bvh(*data / "bvh/cmu_131_01.bvh", cmu), 240)});
        BvhReadOptions cm;
        cm.scale = 0.01;
        takes.push_back({"bandai_walk", read_bvh(*data / "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh", cm)});
    } else {
        std::printf("[ godot    ] shared data not found: CMU and Bandai-Namco takes skipped\n");
    }
    for (const Take& t : takes) {
        write_fbx(t.clip, dir / (t.name + ".fbx"));
        write_gltf(t.clip, dir / (t.name + ".glb"));
    }
    // A solved take, written by `huecap solve` itself.
    const Clip truth = test::synthetic_clip(find_skeleton_template("paper15"), 60, 30.0, 11);
    write_trc(test::joints_as_markers(truth), dir / "paper15_markers.trc");
    const auto r = test::run_command(test::shell_quote(test::huecap_exe().string()) + " solve " +
                                     test::shell_quote((dir / "paper15_markers.trc").string()) +
                                     " --skeleton paper15 -q -o " + test::shell_quote((dir / "paper15.fbx").string()) +
                                     " -o " + test::shell_quote((dir / "paper15.glb").string()) + " -o " +
                                     test::shell_quote((dir / "paper15.bvh").string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    takes.push_back({"paper15", read_bvh(dir / "paper15.bvh")});
    // The CMU walk onto the Blender-made character (`huecap convert --onto`): GLB and FBX with
    // the character's skinned mesh, and BVH for huecap's own forward kinematics.
    std::string why;
    const auto rigs = have_data ? test::make_blender_rigs("character", why) : std::nullopt;
    if (rigs) {
        write_bvh(takes[1].clip, dir / "cmu_cut.bvh");  // the CMU walk's first 2 s
        for (const char* ext : {".glb", ".fbx", ".bvh"}) {
            const auto c = test::run_command(test::shell_quote(test::huecap_exe().string()) + " convert " +
                                             test::shell_quote((dir / "cmu_cut.bvh").string()) + " " +
                                             test::shell_quote((dir / (std::string("onto_character") + ext)).string()) +
                                             " --onto " + test::shell_quote((*rigs / "character.fbx").string()));
            ASSERT_EQ(c.exit_code, 0) << c.output;
        }
        takes.push_back({"onto_character", read_bvh(dir / "onto_character.bvh"), true});
    } else {
        std::printf("[ godot    ] no Blender-made character (%s): --onto takes skipped\n",
                    why.empty() ? "shared data not found" : why.c_str());
    }

    test::GodotProject project("godot_project");
    for (const Take& t : takes) {
        std::vector<double> times;
        for (int f : three_frames(t.clip)) times.push_back(f / t.clip.rate);
        std::vector<std::string> joints;
        for (const Joint& j : t.clip.skeleton.joints) joints.push_back(j.name);
        for (const char* ext : {".glb", ".fbx"}) project.add(dir / (t.name + ext), t.clip.rate, times, joints);
    }
    bool started = false;
    std::string log;
    const auto results = project.run(started, log);
    if (!started) GTEST_SKIP() << "Godot could not start or import here; Godot checks skipped. Its output:\n" << log;

    for (const Take& t : takes) {
        for (const std::string ext : {".glb", ".fbx"}) {
            const std::string file = t.name + ext;
            SCOPED_TRACE(file);
            ASSERT_TRUE(results.count(file)) << "no Godot result";
            const nlohmann::json& g = results.at(file);
            ASSERT_FALSE(g.contains("error")) << g["error"];
            ASSERT_EQ(g["animations"].size(), 1u);
            const Clip& clip = t.clip;
            EXPECT_NEAR(g["length"].get<double>(), (clip.frame_count() - 1) / clip.rate, 1e-3);
            EXPECT_NEAR(g["key_step"].get<double>(), 1.0 / clip.rate, 1e-4);
            EXPECT_EQ(g["tracks"], clip.joint_count());
            if (ext == ".glb" || t.character) {
                EXPECT_GE(g["skinned"].get<int>(), 1) << (t.character ? "the character's mesh, skinned" : "the body mesh, skinned");
                EXPECT_GT(g["vertices"].get<int>(), 0);
            } else {
                EXPECT_EQ(g["meshes"], 0);
            }
            double worst = 0;
            int compared = 0;
            const auto frames = three_frames(clip);
            ASSERT_EQ(g["positions"].size(), frames.size());
            for (std::size_t i = 0; i < frames.size(); ++i) {
                const auto expected = world_positions(clip, frames[i]);
                const auto& got = g["positions"][i];
                for (int j = 0; j < clip.joint_count(); ++j) {
                    const std::string& name = clip.skeleton.joints[j].name;
                    if (!got.contains(name)) {
                        ADD_FAILURE() << "Godot has no joint " << name;
                        continue;
                    }
                    const Eigen::Vector3d p(got[name][0], got[name][1], got[name][2]);
                    const double e = (p - expected[j]).norm();
                    worst = std::max(worst, e);
                    ++compared;
                    EXPECT_LT(e, 1e-3) << name << " at frame " << frames[i] << ": Godot " << p.transpose()
                                       << ", huecap " << expected[j].transpose();
                }
            }
            std::printf("[ godot    ] %s: %.4f s, %d tracks, %d skinned meshes (%d vertices), %d joint positions, max error %.4f mm\n",
                        file.c_str(), g["length"].get<double>(), g["tracks"].get<int>(), g["skinned"].get<int>(),
                        g["vertices"].get<int>(), compared, 1000 * worst);
        }
    }
}

}  // namespace
}  // namespace huecap
