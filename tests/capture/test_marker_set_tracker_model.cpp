// The tracker model huecap capture and huecap demo build from a marker set: names and colour
// classes from the set, rest positions from its skeleton template standing with the arms down.
#include <gtest/gtest.h>

#include "huecap/error.hpp"
#include "huecap/solve/skeleton_template.hpp"
#include "huecap/capture/marker_set_tracker_model.hpp"

namespace {

using namespace huecap;

const TrackerMarker& marker(const TrackerModel& model, const std::string& name) {
    for (const TrackerMarker& m : model.markers)
        if (m.name == name) return m;
    throw Error("no marker " + name);
}

TEST(MarkerSetTrackerModel, Paper15NamesColoursAndArmsDownRest) {
    const MarkerSet set = find_marker_set("paper15");
    const MarkerColourSet colours = default_marker_colours();
    const TrackerModel model = tracker_model_from_marker_set(set, colours);
    EXPECT_NO_THROW(model.validate());
    ASSERT_EQ(model.markers.size(), set.markers.size());
    for (std::size_t i = 0; i < set.markers.size(); ++i) {
        EXPECT_EQ(model.markers[i].name, set.markers[i].name);
        EXPECT_EQ(model.markers[i].colour_class, colours.index_of(set.markers[i].colour)) << set.markers[i].name;
        EXPECT_GE(model.markers[i].colour_class, 0);
    }
    // Arms hang straight down from the shoulders, keeping the template's segment lengths.
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const auto rest = t.skeleton.rest_positions();
    for (const char* side : {"l_", "r_"}) {
        const std::string s = side;
        const auto at = [&](const std::string& j) { return rest[static_cast<std::size_t>(t.skeleton.find(s + j))]; };
        const Eigen::Vector3d sh = marker(model, s + "shoulder").rest_position;
        const Eigen::Vector3d el = marker(model, s + "elbow").rest_position;
        const Eigen::Vector3d wr = marker(model, s + "wrist").rest_position;
        EXPECT_LT((sh - at("shoulder")).norm(), 1e-12);
        EXPECT_LT((el - (sh - Eigen::Vector3d(0, (at("elbow") - at("shoulder")).norm(), 0))).norm(), 1e-12);
        EXPECT_LT((wr - (el - Eigen::Vector3d(0, (at("wrist") - at("elbow")).norm(), 0))).norm(), 1e-12);
        // Legs as the template has them.
        EXPECT_LT((marker(model, s + "knee").rest_position - at("knee")).norm(), 1e-12);
    }
    EXPECT_EQ(optional_marker_names(set), (std::vector<std::string>{"l_toe", "r_toe"}));
}

TEST(MarkerSetTrackerModel, SetsThatCannotBeTrackedAreNamed) {
    const MarkerColourSet colours = default_marker_colours();
    const MarkerSet paper15 = find_marker_set("paper15");
    auto message = [&](const MarkerSet& set) {
        try {
            tracker_model_from_marker_set(set, colours);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    MarkerSet no_skeleton = paper15;
    no_skeleton.default_skeleton.clear();
    EXPECT_NE(message(no_skeleton).find("names no skeleton template"), std::string::npos);
    MarkerSet unknown_colour = paper15;
    unknown_colour.markers[3].colour = "mauve";
    EXPECT_NE(message(unknown_colour).find("'mauve'"), std::string::npos) << message(unknown_colour);
    MarkerSet passive = paper15;
    passive.markers[0].colour.clear();
    EXPECT_NE(message(passive).find("has no colour"), std::string::npos);
    MarkerSet off_body = paper15;
    off_body.markers[1].name = "tail";
    off_body.markers[1].joint = "tail";
    EXPECT_NE(message(off_body).find("'tail'"), std::string::npos) << message(off_body);
}

// Each marker's parent is the marker on the nearest joint above it, on every set the capture
// ships with colours: the chains the body check holds labels to.
TEST(MarkerSetTrackerModel, ParentsFollowTheSkeleton) {
    const MarkerColourSet colours = default_marker_colours();
    for (const char* name : {"paper15", "limbs16"}) {
        const TrackerModel model = tracker_model_from_marker_set(find_marker_set(name), colours);
        auto parent_of = [&](const std::string& marker) {
            for (const TrackerMarker& m : model.markers)
                if (m.name == marker) return m.parent >= 0 ? model.markers[static_cast<std::size_t>(m.parent)].name : std::string("-");
            return std::string("(absent)");
        };
        EXPECT_EQ(parent_of("pelvis"), "-") << name;
        EXPECT_EQ(parent_of("chest"), "pelvis") << name;
        EXPECT_EQ(parent_of("head"), "neck") << name;
        EXPECT_EQ(parent_of("l_shoulder"), "chest") << name;
        EXPECT_EQ(parent_of("l_wrist"), "l_elbow") << name;
        EXPECT_EQ(parent_of("r_elbow"), "r_shoulder") << name;
        EXPECT_EQ(parent_of("l_hip"), "pelvis") << name;
        EXPECT_EQ(parent_of("r_ankle"), "r_knee") << name;
        EXPECT_NO_THROW(model.validate());
    }
    const TrackerModel limbs = tracker_model_from_marker_set(find_marker_set("limbs16"), colours);
    ASSERT_EQ(limbs.markers.size(), 16u);
    // One colour along each arm: three markers share a class.
    int red = 0;
    for (const TrackerMarker& m : limbs.markers) red += m.colour_class == limbs.markers[4].colour_class;
    EXPECT_EQ(red, 3);
}

}  // namespace
