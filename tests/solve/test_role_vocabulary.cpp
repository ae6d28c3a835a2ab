// Role guessing for a rig from any tool: a generated family of rigs in the naming schemes huecap
// meets (CMU in both conversions, Daz, Mixamo with and without its namespace, Bandai-Namco BVH and
// game rigs, Unreal UE4/UE5, OpenSim, Unity/VRM humanoid, huecap's own, hand-made rigs with a
// side letter or word before the part), each also in lower and upper case and with its
// separators swapped, must resolve every role to the joint the scheme means.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "huecap/solve/skeleton_template.hpp"

using namespace huecap;

namespace {

// One joint of a rig description: `{s}`, `{S}` and `{Side}` in a name stand for the side
// (l/L/Left, r/R/Right); such a joint is written once per side, its role prefixed l_ / r_.
struct RigJoint {
    std::string name;
    std::string parent;  // "" for the root
    std::string role;    // "" when the joint plays none
};

struct RigStyle {
    std::string scheme;
    std::vector<RigJoint> joints;
};

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

std::string for_side(const std::string& name, bool left) {
    std::string s = replaced(name, "{Side}", left ? "Left" : "Right");
    s = replaced(s, "{S}", left ? "L" : "R");
    return replaced(s, "{s}", left ? "l" : "r");
}

bool sided(const std::string& name) { return name.find('{') != std::string::npos; }

struct Rig {
    Skeleton skeleton;
    std::vector<std::string> expected;  // joint name per role, "" for none
};

// The rig with every name passed through `spell`; joints in the order listed, left then right.
template <class Spell>
Rig build(const RigStyle& style, Spell spell) {
    Rig rig;
    rig.expected.assign(kRoleCount, "");
    auto add = [&](const RigJoint& j, const std::string& name, const std::string& parent, const std::string& role) {
        Joint joint;
        joint.name = spell(name);
        joint.parent = parent.empty() ? kNoParent : rig.skeleton.find(spell(parent));
        ASSERT_TRUE(parent.empty() || joint.parent >= 0) << style.scheme << ": " << parent << " before " << name;
        joint.offset = Eigen::Vector3d(0.01 * rig.skeleton.joint_count(), 0.1, 0.0);
        rig.skeleton.joints.push_back(joint);
        for (int r = 0; r < kRoleCount; ++r)
            if (!role.empty() && role == role_name(static_cast<Role>(r))) rig.expected[r] = joint.name;
        (void)j;
    };
    // Sided chains are listed per side: first every left joint, then every right one, so a
    // sided joint's parent (sided or not) is always in place before it.
    for (const RigJoint& j : style.joints)
        if (!sided(j.name)) add(j, j.name, j.parent, j.role);
    for (bool left : {true, false})
        for (const RigJoint& j : style.joints)
            if (sided(j.name))
                add(j, for_side(j.name, left), sided(j.parent) ? for_side(j.parent, left) : j.parent,
                    j.role.empty() ? "" : (left ? "l_" : "r_") + j.role);
    rig.skeleton.validate();
    return rig;
}

// A limb set: shoulder..toe part names after a side spelling, hanging from `chest` and `pelvis`.
std::vector<RigJoint> limbs(const std::string& side, const std::vector<std::string>& parts, const std::string& chest,
                            const std::string& pelvis, const std::string& after = "") {
    // parts: clavicle (or ""), shoulder, elbow, wrist, hip, knee, ankle, toe
    auto n = [&](const std::string& part) { return side + part + after; };
    std::vector<RigJoint> out;
    std::string arm_root = chest;
    if (!parts[0].empty()) {
        out.push_back({n(parts[0]), chest, ""});
        arm_root = n(parts[0]);
    }
    out.push_back({n(parts[1]), arm_root, "shoulder"});
    out.push_back({n(parts[2]), n(parts[1]), "elbow"});
    out.push_back({n(parts[3]), n(parts[2]), "wrist"});
    out.push_back({n(parts[4]), pelvis, "hip"});
    out.push_back({n(parts[5]), n(parts[4]), "knee"});
    out.push_back({n(parts[6]), n(parts[5]), "ankle"});
    if (!parts[7].empty()) out.push_back({n(parts[7]), n(parts[6]), "toe"});
    return out;
}

std::vector<RigJoint> joined(std::vector<RigJoint> a, const std::vector<RigJoint>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

std::vector<RigStyle> styles() {
    std::vector<RigStyle> out;
    // CMU as converted from ASF/AMC (cmu_131_01.bvh): the neck is Neck, the joint between lowerneck
    // and upperneck (a marker at lowerneck, the neck's base, sits inside the chest), the clavicles
    // and lowerneck hang from Chest2, LeftShoulder is the upper arm, the wrist is LeftWrist (lhand,
    // the hand bone beyond it, is not the wrist).
    out.push_back({"cmu", {{"Hips", "", "pelvis"}, {"{S}HipJoint", "Hips", ""}, {"{Side}Hip", "{S}HipJoint", "hip"},
                           {"{Side}Knee", "{Side}Hip", "knee"}, {"{Side}Ankle", "{Side}Knee", "ankle"},
                           {"{Side}Toe", "{Side}Ankle", "toe"}, {"lowerback", "Hips", ""}, {"Chest", "lowerback", ""},
                           {"Chest2", "Chest", "chest"}, {"lowerneck", "Chest2", ""}, {"Neck", "lowerneck", "neck"},
                           {"Head", "Neck", "head"}, {"{Side}Collar", "Chest2", ""},
                           {"{Side}Shoulder", "{Side}Collar", "shoulder"}, {"{Side}Elbow", "{Side}Shoulder", "elbow"},
                           {"{Side}Wrist", "{Side}Elbow", "wrist"}, {"{s}hand", "{Side}Wrist", ""},
                           {"{S}Fingers", "{s}hand", ""}, {"{S}Thumb", "{s}hand", ""}}});
    // CMU's MotionBuilder-friendly conversion, and most MotionBuilder BVH.
    out.push_back({"cmu_motionbuilder",
                   joined({{"Hips", "", "pelvis"}, {"LowerBack", "Hips", ""}, {"Spine", "LowerBack", ""},
                           {"Spine1", "Spine", "chest"}, {"Neck", "Spine1", "neck"}, {"Neck1", "Neck", ""},
                           {"Head", "Neck1", "head"}},
                          limbs("{Side}", {"Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot", "ToeBase"},
                                "Spine1", "Hips"))});
    // Daz / Poser BVH.
    out.push_back({"daz", joined({{"hip", "", "pelvis"}, {"abdomen", "hip", ""}, {"chest", "abdomen", "chest"},
                                  {"neck", "chest", "neck"}, {"head", "neck", "head"}},
                                 limbs("{s}", {"Collar", "Shldr", "ForeArm", "Hand", "Thigh", "Shin", "Foot", ""},
                                       "chest", "hip"))});
    // Mixamo, with its namespace, a numbered one, and none (a BVH written without it).
    for (const std::string ns : {"mixamorig:", "mixamorig1:", ""}) {
        RigStyle s{"mixamo " + ns,
                   joined({{ns + "Hips", "", "pelvis"}, {ns + "Spine", ns + "Hips", ""}, {ns + "Spine1", ns + "Spine", ""},
                           {ns + "Spine2", ns + "Spine1", "chest"}, {ns + "Neck", ns + "Spine2", "neck"},
                           {ns + "Head", ns + "Neck", "head"}, {ns + "HeadTop_End", ns + "Head", ""}},
                          limbs(ns + "{Side}", {"Shoulder", "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot", "ToeBase"},
                                ns + "Spine2", ns + "Hips"))};
        out.push_back(s);
    }
    // Bandai-Namco's motion dataset BVH, and game rigs in its joint_ style.
    out.push_back({"bandai_namco", joined({{"joint_Root", "", ""}, {"Hips", "joint_Root", "pelvis"}, {"Spine", "Hips", ""},
                                           {"Chest", "Spine", "chest"}, {"Neck", "Chest", "neck"}, {"Head", "Neck", "head"}},
                                          limbs("", {"Shoulder", "UpperArm", "LowerArm", "Hand", "UpperLeg", "LowerLeg", "Foot", "Toes"},
                                                "Chest", "Hips", "_{S}"))});
    out.push_back({"bandai_namco joint_", joined({{"joint_HipMaster", "", "pelvis"}, {"joint_TorsoA", "joint_HipMaster", ""},
                                                  {"joint_TorsoB", "joint_TorsoA", ""}, {"joint_TorsoC", "joint_TorsoB", "chest"},
                                                  {"joint_Neck", "joint_TorsoC", "neck"}, {"joint_Head", "joint_Neck", "head"}},
                                                 limbs("joint_", {"Clavicle", "Shoulder", "Elbow", "Hand", "Hip", "Knee", "Foot", "Toe"},
                                                       "joint_TorsoC", "joint_HipMaster", "{S}T"))});
    // Unreal mannequins: UE4 (spine_01..03) and UE5 (spine_01..05).
    for (int spines : {3, 5}) {
        std::vector<RigJoint> j{{"root", "", ""}, {"pelvis", "root", "pelvis"}};
        for (int k = 1; k <= spines; ++k)
            j.push_back({"spine_0" + std::to_string(k), k == 1 ? "pelvis" : "spine_0" + std::to_string(k - 1),
                         k == spines ? "chest" : ""});
        const std::string top = "spine_0" + std::to_string(spines);
        j.push_back({"neck_01", top, "neck"});
        j.push_back({"head", "neck_01", "head"});
        out.push_back({"unreal " + std::to_string(spines),
                       joined(j, limbs("", {"clavicle", "upperarm", "lowerarm", "hand", "thigh", "calf", "foot", "ball"},
                                       top, "pelvis", "_{s}"))});
    }
    // OpenSim models (gait2392's legs, the Rajagopal arms): bodies named by their bone.
    out.push_back({"opensim", {{"pelvis", "", "pelvis"}, {"femur_{s}", "pelvis", "hip"}, {"tibia_{s}", "femur_{s}", "knee"},
                               {"patella_{s}", "tibia_{s}", ""}, {"talus_{s}", "tibia_{s}", "ankle"},
                               {"calcn_{s}", "talus_{s}", ""}, {"toes_{s}", "calcn_{s}", "toe"}, {"torso", "pelvis", "chest"},
                               {"humerus_{s}", "torso", "shoulder"}, {"ulna_{s}", "humerus_{s}", ""},
                               {"radius_{s}", "ulna_{s}", "elbow"}, {"hand_{s}", "radius_{s}", "wrist"}}});
    // Unity / VRM humanoid bones: the clavicles and the neck hang from UpperChest.
    out.push_back({"humanoid", joined({{"Hips", "", "pelvis"}, {"Spine", "Hips", ""}, {"Chest", "Spine", ""},
                                       {"UpperChest", "Chest", "chest"}, {"Neck", "UpperChest", "neck"}, {"Head", "Neck", "head"}},
                                      limbs("{Side}", {"Shoulder", "UpperArm", "LowerArm", "Hand", "UpperLeg", "LowerLeg", "Foot", "Toes"},
                                            "UpperChest", "Hips"))});
    // huecap's own names (paper15 and its extensions).
    out.push_back({"huecap", joined({{"pelvis", "", "pelvis"}, {"spine", "pelvis", ""}, {"chest", "spine", "chest"},
                                     {"neck", "chest", "neck"}, {"head", "neck", "head"}},
                                    limbs("{s}_", {"clavicle", "shoulder", "elbow", "wrist", "hip", "knee", "ankle", "toe"},
                                          "chest", "pelvis"))});
    // Hand-made rigs: a side letter or word before the part, in the spellings tools default to.
    out.push_back({"generic L_", joined({{"Root", "", "pelvis"}, {"Spine", "Root", ""}, {"Thorax", "Spine", "chest"},
                                         {"Neck", "Thorax", "neck"}, {"Head", "Neck", "head"}},
                                        limbs("{S}_", {"", "UpperArm", "ForeArm", "Hand", "Thigh", "Shin", "Foot", "Toes"},
                                              "Thorax", "Root"))});
    out.push_back({"generic l", joined({{"Hips", "", "pelvis"}, {"Torso", "Hips", "chest"}, {"Neck1", "Torso", "neck"},
                                        {"Head", "Neck1", "head"}},
                                       limbs("{s}", {"", "UpperArm", "LowerArm", "Wrist", "Hip", "Calf", "Ankle", "Toe"},
                                             "Torso", "Hips"))});
    out.push_back({"generic Left", joined({{"Pelvis", "", "pelvis"}, {"UpperChest", "Pelvis", "chest"},
                                           {"LowerNeck", "UpperChest", "neck"}, {"Head", "LowerNeck", "head"}},
                                          limbs("{Side}", {"", "UpperArm", "LowerArm", "Wrist", "Thigh", "Shin", "Ankle", "Toes"},
                                                "UpperChest", "Pelvis"))});
    return out;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}
std::string upper(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return s;
}
// The part after a namespace keeps its colon: only the separators between words change.
std::string separators(std::string s, char to) {
    for (std::size_t i = s.rfind(':') == std::string::npos ? 0 : s.rfind(':') + 1; i < s.size(); ++i)
        if (s[i] == '_') s[i] = to;
    return s;
}

void expect_roles(const std::string& what, const Rig& rig) {
    const SkeletonTemplate t = template_from_skeleton(rig.skeleton, "rig");
    for (int r = 0; r < kRoleCount; ++r) {
        const std::string got = t.roles[r] < 0 ? "" : t.skeleton.joints[t.roles[r]].name;
        EXPECT_EQ(got, rig.expected[r]) << what << ": role " << role_name(static_cast<Role>(r));
    }
}

}  // namespace

TEST(RoleVocabulary, EverySchemeResolvesEveryRole) {
    int rigs = 0;
    for (const RigStyle& style : styles()) {
        expect_roles(style.scheme, build(style, [](const std::string& s) { return s; }));
        expect_roles(style.scheme + " lower case", build(style, lower));
        expect_roles(style.scheme + " upper case", build(style, upper));
        for (char sep : {'-', '.', ' '})
            expect_roles(style.scheme + " with '" + std::string(1, sep) + "'",
                         build(style, [sep](const std::string& s) { return separators(s, sep); }));
        rigs += 6;
    }
    EXPECT_GE(rigs, 6 * 16);
}

TEST(RoleVocabulary, ASubjectOrFileNamespaceDoesNotMatter) {
    // "Take1:LeftUpLeg" (a subject prefix) and "Armature|LeftUpLeg" (Blender's path) read as LeftUpLeg.
    const std::vector<RigStyle> all = styles();
    const RigStyle& mb = all[1];
    for (const std::string prefix : {"Take1:", "Armature|", "Male_Subject:"}) {
        expect_roles(mb.scheme + " under " + prefix, build(mb, [&](const std::string& s) { return prefix + s; }));
    }
}

TEST(RoleVocabulary, ExplicitRolesWinAndTheRestIsGuessed) {
    const SkeletonTemplate t = parse_skeleton_template(R"({
        "format": "huecap-skeleton", "version": 1, "name": "explicit",
        "roles": {"chest": "torso"},
        "joints": [{"name": "pelvis", "parent": null, "offset": [0, 1, 0]},
                   {"name": "torso", "parent": "pelvis", "offset": [0, 0.1, 0]},
                   {"name": "chest", "parent": "torso", "offset": [0, 0.3, 0]},
                   {"name": "l_hip", "parent": "pelvis", "offset": [0.1, 0, 0]},
                   {"name": "l_knee", "parent": "l_hip", "offset": [0, -0.4, 0]}]})", "explicit.skeleton.json");
    EXPECT_EQ(t.role(Role::Chest), t.skeleton.find("torso"));
    EXPECT_EQ(t.role(Role::LeftKnee), t.skeleton.find("l_knee"));
    EXPECT_EQ(t.role(Role::RightKnee), -1);
}
