// write_motion picks the writer by extension (any case), validates the clip first, and leaves no
// file when it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "clip_fixtures.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/motion_writer.hpp"
#include "huecap/io/bvh.hpp"
#include "support/test_support.hpp"

namespace huecap {
namespace {

namespace fs = std::filesystem;

TEST(MotionWriter, PicksTheWriterByExtension) {
    const fs::path dir = test::scratch_dir("motion_writer");
    const Clip clip = test::make_mixed_clip(12, 30.0);
    write_motion(clip, dir / "take.BVH");
    const Clip back = read_bvh(dir / "take.BVH");
    EXPECT_EQ(back.frame_count(), 12);
    EXPECT_EQ(back.joint_count(), clip.joint_count());
    write_motion(clip, dir / "take.glb");
    EXPECT_EQ(read_file(dir / "take.glb").substr(0, 4), "glTF");
    write_motion(clip, dir / "take.gltf");
    EXPECT_EQ(read_file(dir / "take.gltf").substr(0, 1), "{");
    write_motion(clip, dir / "take.FBX");
    EXPECT_EQ(read_file(dir / "take.FBX").substr(0, 18), "Kaydara FBX Binary");
    write_motion(clip, dir / "joints.csv");
    EXPECT_NE(read_file(dir / "joints.csv").find("Hips_x"), std::string::npos);
    MotionWriteOptions cm;
    cm.bvh.units = LengthUnit::Centimetre;
    write_motion(clip, dir / "cm.bvh", cm);
    BvhReadOptions centimetres;
    centimetres.scale = 0.01;
    EXPECT_NEAR(read_bvh(dir / "cm.bvh", centimetres).translation(5, 0).y(), clip.translation(5, 0).y(), 1e-6);
}

TEST(MotionWriter, RefusesUnknownExtensionsAndBadClipsWithoutAFile) {
    const fs::path dir = test::scratch_dir("motion_writer_refused");
    const Clip clip = test::make_mixed_clip(6);
    for (const char* name : {"take.trc", "take.c3d", "take", "take.dae"}) {
        EXPECT_FALSE(is_motion_path(name)) << name;
        try {
            write_motion(clip, dir / name);
            ADD_FAILURE() << "no error for " << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(".bvh"), std::string::npos) << e.what();
        }
    }
    Clip bad = clip;
    bad.translation(2, 4).x() = NAN;
    for (const char* name : {"bad.bvh", "bad.glb", "bad.fbx", "bad.csv"}) {
        try {
            write_motion(bad, dir / name);
            ADD_FAILURE() << "no error for " << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("frame 2, joint LeftFoot"), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace huecap
