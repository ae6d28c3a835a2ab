// Joint name maps: the built-in data loads, each naming scheme is recognised on skeletons that
// use it, explicit pairs and user maps work, malformed maps fail with their place.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "huecap/error.hpp"
#include "huecap/import/joint_pairing.hpp"
#include "support/test_support.hpp"

namespace {

// A chain-free skeleton with the given names (the maps only look at names).
huecap::Skeleton named(const std::vector<std::string>& names) {
    huecap::Skeleton s;
    for (std::size_t i = 0; i < names.size(); ++i) {
        huecap::Joint j;
        j.name = names[i];
        j.parent = i == 0 ? huecap::kNoParent : 0;
        j.offset = Eigen::Vector3d(0, 0.1 * static_cast<double>(i), 0);
        s.joints.push_back(j);
    }
    return s;
}

const std::vector<huecap::NameMap>& maps() {
    static const auto m = huecap::builtin_name_maps();
    return m;
}

TEST(NameMaps, BuiltInMapsLoadAndUseOnlyCanonicalNames) {
    std::set<std::string> names;
    for (const auto& m : maps()) names.insert(m.name);
    for (const char* expected : {"huecap", "cmu", "cmu_motionbuilder", "mixamo", "unreal", "bandai_namco"})
        EXPECT_TRUE(names.count(expected)) << expected;
    for (const auto& m : maps()) EXPECT_GE(m.joints.size(), 13u) << m.name;  // paper15's 13 + extras
}

TEST(NameMaps, EachSchemeIsRecognised) {
    struct Case {
        std::vector<std::string> joints;
        std::string scheme;
    };
    const std::vector<Case> cases{
        {{"pelvis", "chest", "neck", "head", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist",
          "l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle"},
         "huecap"},
        {{"Hips", "LHipJoint", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "lowerback", "Chest", "Chest2",
          "lowerneck", "Neck", "Head", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist"},
         "cmu"},
        {{"Hips", "LowerBack", "Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm",
          "LeftHand", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"},
         "cmu_motionbuilder"},
        {{"mixamorig1:Hips", "mixamorig1:Spine", "mixamorig1:Spine1", "mixamorig1:Spine2", "mixamorig1:Neck",
          "mixamorig1:Head", "mixamorig1:LeftShoulder", "mixamorig1:LeftArm", "mixamorig1:LeftForeArm",
          "mixamorig1:LeftHand", "mixamorig1:LeftUpLeg", "mixamorig1:LeftLeg", "mixamorig1:LeftFoot"},
         "mixamo"},
        {{"root", "pelvis", "spine_01", "spine_02", "spine_03", "neck_01", "head", "clavicle_l", "upperarm_l",
          "lowerarm_l", "hand_l", "thigh_l", "calf_l", "foot_l", "ball_l"},
         "unreal"},
        {{"joint_Root", "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
          "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L"},
         "bandai_namco"},
    };
    for (const auto& c : cases) EXPECT_EQ(huecap::detect_name_map(named(c.joints), maps()).name, c.scheme);
}

TEST(NameMaps, SameShortNamesDifferentMeanings) {
    // "LeftShoulder" is the upper arm in CMU's ASF conversion but the clavicle in Mixamo's rig:
    // each skeleton's own scheme decides.
    const auto cmu = named({"Hips", "LeftHip", "LeftKnee", "LeftAnkle", "lowerback", "Chest2", "LeftCollar",
                            "LeftShoulder", "LeftElbow", "LeftWrist"});
    const auto mixamo = named({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine2", "mixamorig:LeftShoulder",
                               "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
                               "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot"});
    const auto pairing = huecap::pair_joints(cmu, mixamo, maps());
    EXPECT_EQ(pairing.source_scheme, "cmu");
    EXPECT_EQ(pairing.target_scheme, "mixamo");
    EXPECT_EQ(pairing.source_of_target[mixamo.find("mixamorig:LeftArm")], cmu.find("LeftShoulder"));
    EXPECT_EQ(pairing.source_of_target[mixamo.find("mixamorig:LeftShoulder")], cmu.find("LeftCollar"));
    EXPECT_EQ(pairing.source_of_target[mixamo.find("mixamorig:Spine")], cmu.find("lowerback"));
}

TEST(NameMaps, UnknownSkeletonIsRefusedWithAHint) {
    try {
        huecap::detect_name_map(named({"a", "b", "c", "d", "e"}), maps());
        FAIL() << "expected an error";
    } catch (const huecap::Error& e) {
        EXPECT_NE(std::string(e.what()).find("--map"), std::string::npos) << e.what();
    }
}

TEST(NameMaps, ExplicitPairsAndUserSchemes) {
    const auto source = named({"Hips", "LeftHip", "LeftKnee", "LeftAnkle"});
    const auto target = named({"Bip01", "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot"});
    const auto dir = huecap::test::scratch_dir("name_maps");
    {
        std::ofstream(dir / "pairs.json") << R"({"pairs": {"Hips": "Bip01", "LeftKnee": "Bip01 L Calf"}})";
        const auto p = huecap::pair_joints_with_map_file(source, target, dir / "pairs.json");
        EXPECT_EQ(p.mapped_count(), 2);
        EXPECT_EQ(p.source_of_target[2], 2);
        EXPECT_EQ(p.source_of_target[1], -1);
    }
    {
        std::ofstream(dir / "biped.json") << R"({"name": "biped", "joints": {"pelvis": "Bip01",
            "l_hip": ["Bip01 L Thigh"], "l_knee": ["Bip01 L Calf"], "l_ankle": ["Bip01 L Foot"]}})";
        const auto p = huecap::pair_joints_with_map_file(source, target, dir / "biped.json");
        EXPECT_EQ(p.target_scheme, "biped");
        EXPECT_EQ(p.mapped_count(), 4);
        EXPECT_EQ(p.canonical.at("l_knee"), std::make_pair(2, 2));
    }
    {
        std::ofstream(dir / "bad_pair.json") << R"({"pairs": {"Hips": "Pelvis"}})";
        EXPECT_THROW(huecap::pair_joints_with_map_file(source, target, dir / "bad_pair.json"), huecap::Error);
    }
}

TEST(NameMaps, MalformedMapsSayWhereAndWhat) {
    try {
        huecap::parse_name_map("{\"joints\": {\"pelvis\": [\"Hips\"],}", "broken.json");
        FAIL();
    } catch (const huecap::ParseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("broken.json: byte"), std::string::npos) << m;
    }
    try {
        huecap::parse_name_map(R"({"joints": {"tail": ["Tail"]}})", "tail.json");
        FAIL();
    } catch (const huecap::ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown canonical joint \"tail\""), std::string::npos) << e.what();
    }
    EXPECT_THROW(huecap::parse_name_map(R"({"name": "x"})", "x.json"), huecap::ParseError);
    EXPECT_THROW(huecap::parse_name_map(R"({"joints": {"pelvis": 3}})", "x.json"), huecap::ParseError);
}

}  // namespace
