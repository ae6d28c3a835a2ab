// Marker names compared after normalising: every spelling of one marker gets one key, and
// different markers keep different keys.
#include <gtest/gtest.h>

#include <random>

#include "huecap/solve/marker_names.hpp"

using namespace huecap;

TEST(MarkerNames, SideSpellingsShareAKey) {
    for (const char* s : {"LKNE", "L_KNE", "l kne", "L.KNE", "KNE_L", "kne.l", "KNE L", "Left_KNE", "LeftKNE",
                          "KNE gauche", "Male:L_KNE", "l-kne", "KNE_left", "KNELeft"})
        EXPECT_EQ(marker_name_key(s), "lkne") << s;
    for (const char* s : {"RKNE", "R_KNE", "r kne", "KNE_R", "Right KNE", "kne droite", "RightKNE", "KNE.R"})
        EXPECT_EQ(marker_name_key(s), "rkne") << s;
    EXPECT_EQ(marker_name_key("r knee 1"), "rknee1");
    EXPECT_EQ(marker_name_key("KneeLeft"), "lknee");
    EXPECT_EQ(marker_name_key("LeftKnee"), "lknee");
    EXPECT_EQ(marker_name_key("L_IAS"), marker_name_key("LIAS"));
    EXPECT_EQ(marker_name_key("R.ASIS"), "rasis");
    EXPECT_EQ(marker_name_key("T\xC3\xAAte"), "tete");  // UTF-8 accent folded
    EXPECT_EQ(marker_name_key("EIAS gauche"), "leias");
}

TEST(MarkerNames, DifferentMarkersStayApart) {
    EXPECT_NE(marker_name_key("LKNE"), marker_name_key("RKNE"));
    EXPECT_NE(marker_name_key("L_FLE"), marker_name_key("L_FME"));
    EXPECT_NE(marker_name_key("LShin1"), marker_name_key("LShin2"));
    // A lone letter is a name, not a side.
    EXPECT_EQ(marker_name_key("L"), "l");
    EXPECT_NE(marker_name_key("L"), marker_name_key("R"));
    // Words that merely start with a side letter keep it as part of the name.
    EXPECT_EQ(marker_name_key("LowerBack"), "lowerback");
}

TEST(MarkerNames, SharedPrefixOfAFileIsRemoved) {
    const auto keys = marker_name_keys({"Skeleton_Hip1", "Skeleton_LThigh2", "*3", "Skeleton_RFoot1"});
    EXPECT_EQ(keys[0], "hip1");
    EXPECT_EQ(keys[1], "lthigh2");
    EXPECT_EQ(keys[2], "");
    EXPECT_EQ(keys[3], "rfoot1");
    // "L_" shared by a one-sided study is the side.
    const auto left = marker_name_keys({"L_IAS", "L_FLE", "L_FAL"});
    EXPECT_EQ(left[0], "lias");
    EXPECT_EQ(left[2], "lfal");
    // A file with one label keeps it whole.
    EXPECT_EQ(marker_name_keys({"Skeleton_Hip1"})[0], "skeletonhip1");
}

// Generated: random base names written in every side convention map back to one key per
// (side, base) and never collide across sides or bases.
TEST(MarkerNames, GeneratedSpellingsRoundTrip) {
    std::mt19937 rng(7);
    const std::string letters = "ABCDEFGHIJKMNOPQSTUVWXYZ";  // no L or R: a base never starts with a side
    for (int trial = 0; trial < 200; ++trial) {
        std::string base;
        const int len = 2 + static_cast<int>(rng() % 4);
        for (int i = 0; i < len; ++i) base.push_back(letters[rng() % letters.size()]);
        std::string lower = base;
        for (auto& c : lower) c = static_cast<char>(std::tolower(c));
        for (const auto& [side, word] : {std::pair<std::string, std::string>{"l", "Left"}, {"r", "Right"}}) {
            const std::string s = side == "l" ? "L" : "R";
            for (const std::string& spelled : {s + base, s + "_" + base, base + "_" + s, word + "_" + lower,
                                               base + "." + side, side + " " + lower, "Sub01:" + s + "_" + base})
                EXPECT_EQ(marker_name_key(spelled), side + lower) << spelled;
        }
    }
}
