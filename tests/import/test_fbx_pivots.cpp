// FBX pivots, rotation offsets and pre-rotations (what Maya and Mixamo files carry), units and
// up axes, from hand-written ASCII FBX: assimp's `$AssimpFbx$` helper nodes fold into the joints,
// and world joint positions follow the FBX transform formula computed here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "huecap/clip.hpp"
#include "huecap/import/animation.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/node_skeleton.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using Eigen::Affine3d;
using Eigen::Vector3d;

namespace {

constexpr long long kTicksPerSecond = 46186158000LL;  // FBX KTime

struct Limb {
    const char* name;
    int parent;  // index, -1 for the root
    Vector3d translation, pre_rotation, rotation_offset, rotation_pivot;
};

// Hips (pre-rotated 90 degrees about Z) -> Spine (offset, pivot, pre-rotation) -> Head. Spine's
// X rotation is animated 0, 45, 90 degrees at 0, 0.5, 1 s.
const std::vector<Limb>& limbs() {
    static const std::vector<Limb> l{
        {"Hips", -1, {0, 100, 0}, {0, 0, 90}, {0, 0, 0}, {0, 0, 0}},
        {"Spine", 0, {10, 0, 0}, {30, 0, 0}, {0, 5, 0}, {1, 0, 0}},
        {"Head", 1, {0, 20, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}},
    };
    return l;
}
const double kSpineX[] = {0, 45, 90};

// FBX Euler XYZ: rotate about X, then Y, then Z.
Eigen::Matrix3d euler_xyz(const Vector3d& deg) {
    const Vector3d r = deg * M_PI / 180;
    return (Eigen::AngleAxisd(r.z(), Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Vector3d::UnitY()) *
            Eigen::AngleAxisd(r.x(), Vector3d::UnitX()))
        .toRotationMatrix();
}

// World origin of each limb at key k, in file units and axes:
// T * Roff * Rp * Rpre * R * Rp^-1 (no scaling, no post-rotation).
std::vector<Vector3d> expected_file_positions(int key) {
    std::vector<Affine3d> world;
    std::vector<Vector3d> out;
    for (const Limb& l : limbs()) {
        const Vector3d rotation = std::string(l.name) == "Spine" ? Vector3d(kSpineX[key], 0, 0) : Vector3d::Zero();
        Affine3d local = Eigen::Translation3d(l.translation) * Eigen::Translation3d(l.rotation_offset) *
                         Eigen::Translation3d(l.rotation_pivot) * Affine3d(euler_xyz(l.pre_rotation)) *
                         Affine3d(euler_xyz(rotation)) * Eigen::Translation3d(-l.rotation_pivot);
        world.push_back(l.parent < 0 ? local : world[l.parent] * local);
        out.push_back(world.back().translation());
    }
    return out;
}

std::string v3(const Vector3d& v) {
    char b[96];
    std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g", v.x(), v.y(), v.z());
    return b;
}

std::string ascii_fbx(double unit_scale_factor, bool z_up) {
    std::string s = "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n";
    s += "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n";
    auto p_int = [&](const char* k, int v) { s += std::string("\t\tP: \"") + k + "\", \"int\", \"Integer\", \"\"," + std::to_string(v) + "\n"; };
    p_int("UpAxis", z_up ? 2 : 1);
    p_int("UpAxisSign", 1);
    p_int("FrontAxis", z_up ? 1 : 2);
    p_int("FrontAxisSign", z_up ? -1 : 1);
    p_int("CoordAxis", 0);
    p_int("CoordAxisSign", 1);
    s += "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," + std::to_string(unit_scale_factor) + "\n";
    s += "\t\tP: \"TimeMode\", \"enum\", \"\", \"\",6\n\t}\n}\n";
    s += "Objects:  {\n";
    for (std::size_t i = 0; i < limbs().size(); ++i) {
        const Limb& l = limbs()[i];
        const std::string id = std::to_string(2001 + i), attr = std::to_string(1001 + i);
        s += "\tNodeAttribute: " + attr + ", \"NodeAttribute::" + l.name + "\", \"LimbNode\" {\n\t\tTypeFlags: \"Skeleton\"\n\t}\n";
        s += "\tModel: " + id + ", \"Model::" + l.name + "\", \"LimbNode\" {\n\t\tVersion: 232\n\t\tProperties70:  {\n";
        s += "\t\t\tP: \"RotationActive\", \"bool\", \"\", \"\",1\n";
        s += "\t\t\tP: \"PreRotation\", \"Vector3D\", \"Vector\", \"\"," + v3(l.pre_rotation) + "\n";
        s += "\t\t\tP: \"RotationOffset\", \"Vector3D\", \"Vector\", \"\"," + v3(l.rotation_offset) + "\n";
        s += "\t\t\tP: \"RotationPivot\", \"Vector3D\", \"Vector\", \"\"," + v3(l.rotation_pivot) + "\n";
        s += "\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\"," + v3(l.translation) + "\n";
        s += "\t\t}\n\t}\n";
    }
    s += "\tAnimationStack: 3001, \"AnimStack::Take 001\", \"\" {\n\t\tProperties70:  {\n\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\"," +
         std::to_string(kTicksPerSecond) + "\n\t\t}\n\t}\n";
    s += "\tAnimationLayer: 3002, \"AnimLayer::BaseLayer\", \"\" {\n\t}\n";
    s += "\tAnimationCurveNode: 3003, \"AnimCurveNode::R\", \"\" {\n\t\tProperties70:  {\n"
         "\t\t\tP: \"d|X\", \"Number\", \"\", \"A\",0\n\t\t\tP: \"d|Y\", \"Number\", \"\", \"A\",0\n"
         "\t\t\tP: \"d|Z\", \"Number\", \"\", \"A\",0\n\t\t}\n\t}\n";
    s += "\tAnimationCurve: 3004, \"AnimCurve::\", \"\" {\n\t\tDefault: 0\n\t\tKeyVer: 4008\n";
    s += "\t\tKeyTime: *3 {\n\t\t\ta: 0," + std::to_string(kTicksPerSecond / 2) + "," + std::to_string(kTicksPerSecond) + "\n\t\t}\n";
    s += "\t\tKeyValueFloat: *3 {\n\t\t\ta: 0,45,90\n\t\t}\n";
    s += "\t\tKeyAttrFlags: *1 {\n\t\t\ta: 24836\n\t\t}\n\t\tKeyAttrDataFloat: *4 {\n\t\t\ta: 0,0,0,0\n\t\t}\n";
    s += "\t\tKeyAttrRefCount: *1 {\n\t\t\ta: 3\n\t\t}\n\t}\n}\n";
    s += "Connections:  {\n\tC: \"OO\",2001,0\n\tC: \"OO\",2002,2001\n\tC: \"OO\",2003,2002\n";
    for (int i = 0; i < 3; ++i) s += "\tC: \"OO\"," + std::to_string(1001 + i) + "," + std::to_string(2001 + i) + "\n";
    s += "\tC: \"OO\",3002,3001\n\tC: \"OO\",3003,3002\n\tC: \"OP\",3003,2002, \"Lcl Rotation\"\n\tC: \"OP\",3004,3003, \"d|X\"\n}\n";
    return s;
}

struct Variant {
    double unit_scale_factor;  // centimetres per file unit
    bool z_up;
    bool keep_pivot_nodes;
};

class FbxPivots : public ::testing::TestWithParam<Variant> {};

TEST_P(FbxPivots, HelperNodesFoldAndPositionsFollowTheFbxFormula) {
    const Variant v = GetParam();
    const auto dir = huecap::test::scratch_dir("fbx_pivots");
    const fs::path file = dir / "pivots.fbx";
    std::ofstream(file) << ascii_fbx(v.unit_scale_factor, v.z_up);

    huecap::AssimpReadOptions options;
    options.keep_fbx_pivot_nodes = v.keep_pivot_nodes;
    const huecap::AssimpScene scene(file, options);
    const huecap::NodeSkeleton rig = huecap::build_node_skeleton(scene);
    ASSERT_EQ(rig.skeleton.joint_count(), 3);
    EXPECT_EQ(rig.skeleton.joints[0].name, "Hips");
    EXPECT_EQ(rig.skeleton.joints[1].name, "Spine");
    EXPECT_EQ(rig.skeleton.joints[2].name, "Head");

    huecap::AnimationImportOptions ao;
    ao.rate = 2;  // frames at 0, 0.5 and 1 s: the keys
    const huecap::Clip clip = huecap::sample_animation(scene, rig, ao);
    ASSERT_EQ(clip.frame_count(), 3);
    const double metres = v.unit_scale_factor / 100;
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
        const auto expected = expected_file_positions(k);
        const auto got = huecap::world_positions(clip, k);
        for (int j = 0; j < 3; ++j) {
            const Vector3d e = expected[j] * metres;
            const Vector3d huecap_axes = v.z_up ? Vector3d(e.x(), e.z(), -e.y()) : e;
            worst = std::max(worst, (got[j] - huecap_axes).norm());
        }
    }
    // assimp keeps floats: about 1e-7 of the distance from the origin.
    EXPECT_LT(worst, 1e-6 * std::max(1.0, metres * 100)) << "unit " << v.unit_scale_factor << " cm, " << (v.z_up ? "Z" : "Y") << " up, pivot nodes "
                           << (v.keep_pivot_nodes ? "kept" : "folded by assimp");
    // The pivots matter: without them Head would be elsewhere.
    const auto key2 = expected_file_positions(2);
    EXPECT_GT((key2[2] - Vector3d(0, 100, 0) - Vector3d(0, 10, 0)).norm(), 5.0);
}

INSTANTIATE_TEST_SUITE_P(UnitsAxesPivots, FbxPivots,
                         ::testing::Values(Variant{1.0, false, true}, Variant{2.54, true, true},
                                           Variant{100.0, true, true}));

}  // namespace
