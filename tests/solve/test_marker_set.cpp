// Marker sets and skeleton templates: the shipped JSON files load, and bad documents fail with
// the file and field named.
#include <gtest/gtest.h>

#include <set>

#include "huecap/error.hpp"
#include "huecap/solve/marker_set.hpp"
#include "huecap/solve/skeleton_template.hpp"

using namespace huecap;

TEST(MarkerSet, Paper15HasOneColouredMarkerPerJoint) {
    const MarkerSet set = find_marker_set("paper15");
    EXPECT_EQ(set.name, "paper15");
    EXPECT_EQ(set.default_skeleton, "paper15");
    const std::map<std::string, std::string> colours = {
        {"pelvis", "yellow"},   {"chest", "cyan"},     {"neck", "yellow"},    {"head", "magenta"},
        {"l_shoulder", "red"},  {"l_elbow", "blue"},   {"l_wrist", "magenta"}, {"l_hip", "red"},
        {"l_knee", "cyan"},     {"l_ankle", "red"},    {"r_shoulder", "green"}, {"r_elbow", "blue"},
        // The knees differ in colour: when the legs pass each other in a camera's view, two
        // markers of one colour there would merge into one blob.
        {"r_wrist", "magenta"}, {"r_hip", "green"},    {"r_knee", "yellow"},  {"r_ankle", "green"}};
    for (const auto& [name, colour] : colours) {
        const MarkerDefinition* m = set.find_marker(name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(m->colour, colour) << name;
        EXPECT_EQ(m->joint, name);
        EXPECT_FALSE(m->optional);
        const JointFormula* f = set.find_joint(name);
        ASSERT_NE(f, nullptr);
        EXPECT_EQ(f->markers, std::vector<std::string>{name});
    }
    ASSERT_NE(set.find_marker("l_toe"), nullptr);
    EXPECT_TRUE(set.find_marker("l_toe")->optional);
}

TEST(MarkerSet, Paper15SkeletonIsAnAdultTPoseFacingPlusZ) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const Skeleton& s = t.skeleton;
    EXPECT_NEAR(s.rest_height(), 1.75, 0.03);
    const auto p = s.rest_positions();
    // Left is +X for a character facing +Z with Y up; arms out sideways, toes forward.
    EXPECT_GT(p[s.find("l_wrist")].x(), 0.6);
    EXPECT_LT(p[s.find("r_wrist")].x(), -0.6);
    EXPECT_GT(p[s.find("l_toe")].z(), 0.1);
    EXPECT_TRUE(t.hinges[s.find("l_knee")].has_value());
    EXPECT_FALSE(t.hinges[s.find("l_hip")].has_value());
    for (int r = 0; r < kRoleCount; ++r)
        EXPECT_EQ(t.roles[r], s.find(role_name(static_cast<Role>(r)))) << role_name(static_cast<Role>(r));
    // Every marker set joint exists in its skeleton.
    for (const auto& f : find_marker_set("paper15").joints) EXPECT_GE(s.find(f.joint), 0) << f.joint;
}

TEST(MarkerSet, EveryShippedSetLoadsAndMatchesItsSkeleton) {
    const auto sets = shipped_marker_sets();
    EXPECT_FALSE(sets.empty());
    for (const auto& name : sets) {
        SCOPED_TRACE(name);
        const MarkerSet set = find_marker_set(name);
        ASSERT_FALSE(set.default_skeleton.empty());
        const SkeletonTemplate t = find_skeleton_template(set.default_skeleton);
        for (const auto& f : set.joints) EXPECT_GE(t.skeleton.find(f.joint), 0) << f.joint;
    }
}

static std::string error_of(const std::string& json) {
    try {
        parse_marker_set(json, "mine.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(MarkerSet, BadDocumentsNameTheFileAndField) {
    EXPECT_NE(error_of("{").find("mine.json: byte"), std::string::npos);
    EXPECT_NE(error_of(R"({"format":"huecap-skeleton","name":"x","joints":{}})").find("format"), std::string::npos);
    const std::string no_mean = error_of(R"({"format":"huecap-markerset","name":"x","joints":{"knee":{"means":["K"]}}})");
    EXPECT_NE(no_mean.find("joints.knee.mean"), std::string::npos) << no_mean;
    const std::string offset_without_frame =
        error_of(R"({"format":"huecap-markerset","name":"x","joints":{"knee":{"mean":["K"],"offset":[0,0,0.05]}}})");
    EXPECT_NE(offset_without_frame.find("frame"), std::string::npos) << offset_without_frame;
    EXPECT_THROW(find_marker_set("no_such_set"), Error);
    EXPECT_THROW(find_skeleton_template("no_such_skeleton"), Error);
}

TEST(MarkerSet, FormulaWithFrameAndWidth) {
    const MarkerSet set = parse_marker_set(R"({"format":"huecap-markerset","name":"x","skeleton":"paper15",
      "joints":{"l_hip":{"mean":{"LASI":1,"RASI":1},"frame":{"x":["RASI","LASI"],"y":["SACR",["LASI","RASI"]]},
                 "offset":[0.01,0,0],"offset_per_width":[0.3,-0.2,-0.1],"width":["RASI","LASI"]}}})",
                                           "inline");
    const JointFormula& f = set.joints.at(0);
    EXPECT_EQ(f.markers.size(), 2u);
    ASSERT_TRUE(f.frame.has_value());
    EXPECT_EQ(f.frame->y_to, (std::vector<std::string>{"LASI", "RASI"}));
    EXPECT_EQ(f.all_markers(), (std::vector<std::string>{"LASI", "RASI", "SACR"}));
    EXPECT_DOUBLE_EQ(f.offset_per_width.x(), 0.3);
}

TEST(MarkerSet, LabelsLoseSubjectPrefixesAndUnlabelledPointsAreRecognised) {
    EXPECT_EQ(strip_subject_prefix("Male:LKNE"), "LKNE");
    EXPECT_EQ(strip_subject_prefix("anyname:LKNE"), "LKNE");
    EXPECT_EQ(strip_subject_prefix("LKNE"), "LKNE");
    EXPECT_TRUE(is_unlabelled("*12"));
    EXPECT_TRUE(is_unlabelled("*0"));
    EXPECT_FALSE(is_unlabelled("LKNE"));
    EXPECT_FALSE(is_unlabelled("*LKNE"));
}

// Inputs tests/fuzz/fuzz_marker_set and fuzz_skeleton_template found crashing or escaping as
// nlohmann exceptions.
TEST(MarkerSet, FuzzFoundInputsGiveParseErrors) {
    auto template_error = [](const std::string& json) {
        try {
            parse_skeleton_template(json, "mine.skeleton.json");
        } catch (const ParseError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    // A version nested 300000 arrays deep overflowed the stack when its error message dumped it.
    const std::string deep(300000, '[');
    const std::string nested = R"({"format":"huecap-markerset","version":)" + deep + std::string(deep.size(), ']') + "}";
    EXPECT_NE(error_of(nested).find("mine.json: nested deeper than 64 levels"), std::string::npos);
    EXPECT_NE(template_error(R"({"format":"huecap-skeleton","name":)" + deep).find("nested deeper"), std::string::npos);
    // A number beyond double range was nlohmann's out_of_range.
    const std::string overflow = R"({"format":"huecap-markerset","name":"x","joints":{"k":{"mean":{"K":1e400}}}})";
    EXPECT_NE(error_of(overflow).find("mine.json: not valid JSON"), std::string::npos) << error_of(overflow);
    EXPECT_NE(template_error(R"({"format":"huecap-skeleton","name":"x","joints":[{"name":"r","offset":[0,0,-1e999]}]})")
                  .find("not valid JSON"),
              std::string::npos);
    // get<int>() read version 4294967297 as 1.
    EXPECT_NE(error_of(R"({"format":"huecap-markerset","version":4294967297,"name":"x","joints":{"k":{"mean":"K"}}})")
                  .find("field 'version'"),
              std::string::npos);
    EXPECT_EQ(error_of(R"({"format":"huecap-markerset","version":1,"name":"x","joints":{"k":{"mean":"K"}}})"), "");
}

// Lookups by walking lists made these documents quadratic: one formula naming 60000 markers,
// 60000 declared markers each with its joint, a skeleton of 60000 joints each naming its
// parent. Each took over two minutes; they read in well under a second now.
TEST(MarkerSet, DocumentsOfTensOfThousandsOfEntriesReadInLinearTime) {
    constexpr int n = 60000;
    std::string mean, markers, joints, skeleton;
    for (int i = 0; i < n; ++i) {
        const std::string m = "\"m" + std::to_string(i) + "\"";
        mean += (i ? "," : "") + m;
        markers += std::string(i ? "," : "") + "{\"name\":" + m + ",\"joint\":\"j" + std::to_string(i) + "\"}";
        joints += std::string(i ? "," : "") + "\"j" + std::to_string(i) + "\":{\"mean\":" + m + "}";
        skeleton += std::string(i ? "," : "") + "{\"name\":\"j" + std::to_string(i) + "\",\"parent\":" +
                    (i ? "\"j" + std::to_string(i - 1) + "\"" : std::string("null")) + ",\"offset\":[0,0.01,0]}";
    }
    const MarkerSet wide =
        parse_marker_set(R"({"format":"huecap-markerset","name":"wide","joints":{"k":{"mean":[)" + mean + "]}}}", "wide.json");
    ASSERT_EQ(wide.markers.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(wide.markers[n - 1].joint, "k");
    const MarkerSet many = parse_marker_set(
        R"({"format":"huecap-markerset","name":"many","markers":[)" + markers + "],\"joints\":{" + joints + "}}", "many.json");
    ASSERT_EQ(many.joints.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(many.find_marker("m59999")->joint, "j59999");
    const SkeletonTemplate chain =
        parse_skeleton_template(R"({"format":"huecap-skeleton","name":"chain","joints":[)" + skeleton + "]}", "chain.json");
    ASSERT_EQ(chain.skeleton.joint_count(), n);
    EXPECT_EQ(chain.skeleton.joints[n - 1].parent, n - 2);
}
