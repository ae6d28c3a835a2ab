// skeletons/marker_colours.json: it parses, its classes separate the display colours from skin,
// grey and the distractors, and malformed files fail with the file and what was expected.
#include <gtest/gtest.h>

#include <fstream>

#include "detector_fixture.hpp"
#include "huecap/error.hpp"
#include "support/test_support.hpp"

using namespace huecap;
using huecap::test::shipped_colours;

namespace {

std::string message_of(const std::string& json) {
    try {
        parse_marker_colours(json, "colours.json");
    } catch (const ParseError& e) {
        return e.what();
    }
    return "";
}

const char* kValid = R"({"format": "huecap-marker-colours", "version": 1,
  "colour_model": {"primaries": "ebu", "transfer": "linear"},
  "classes": [{"name": "red", "wavelength_nm": [600, 700], "min_purity": 0.5, "min_luminance": 0.01,
               "display_srgb": [220, 20, 20]},
              {"name": "magenta", "complementary_nm": [535, 560], "min_purity": 0.3, "min_luminance": 0.01,
               "display_srgb": [210, 0, 210]}]})";

}  // namespace

TEST(MarkerColoursFile, ShippedSetHasTheSixClasses) {
    const auto& set = shipped_colours();
    ASSERT_EQ(set.classes.size(), 6u);
    for (const char* name : {"red", "yellow", "green", "cyan", "blue", "magenta"}) EXPECT_GE(set.index_of(name), 0) << name;
    EXPECT_TRUE(set.classes[set.index_of("magenta")].complementary);
    EXPECT_EQ(set.model.primaries.name, "srgb");
    EXPECT_EQ(set.model.transfer, Transfer::srgb);
}

TEST(MarkerColoursFile, DisplayColoursBelongToTheirClassAndNothingNeutralOrSkinDoes) {
    const auto& set = shipped_colours();
    const PixelColourAnalyser analyser(set.model);
    for (size_t k = 0; k < set.classes.size(); ++k) {
        const auto& d = set.classes[k].display_srgb;
        for (double s = 0.3; s <= 1.0001; s += 0.05) {
            const auto c = analyser.analyse(static_cast<std::uint8_t>(d[0] * s + 0.5), static_cast<std::uint8_t>(d[1] * s + 0.5),
                                            static_cast<std::uint8_t>(d[2] * s + 0.5));
            EXPECT_EQ(marker_class_of(set.classes, c), static_cast<int>(k)) << set.classes[k].name << " at " << s;
        }
    }
    // Greys, skin tones and the distractor hues, shaded 30%..100%, belong to no class.
    std::vector<std::array<std::uint8_t, 3>> others = distractor_colours();
    others.push_back({255, 219, 172});  // light skin
    others.push_back({141, 85, 36});    // dark skin
    others.push_back({90, 60, 50});     // brown cloth
    for (int g = 0; g < 256; g += 5) others.push_back({std::uint8_t(g), std::uint8_t(g), std::uint8_t(g)});
    for (const auto& o : others)
        for (double s = 0.3; s <= 1.0001; s += 0.05) {
            const auto c = analyser.analyse(static_cast<std::uint8_t>(o[0] * s + 0.5), static_cast<std::uint8_t>(o[1] * s + 0.5),
                                            static_cast<std::uint8_t>(o[2] * s + 0.5));
            EXPECT_EQ(marker_class_of(set.classes, c), -1)
                << int(o[0]) << "," << int(o[1]) << "," << int(o[2]) << " at " << s << ": " << c.hue.wavelength_nm
                << " nm, purity " << c.hue.purity;
        }
}

TEST(MarkerColoursFile, ParsesAllFields) {
    const MarkerColourSet set = parse_marker_colours(kValid, "colours.json");
    ASSERT_EQ(set.classes.size(), 2u);
    EXPECT_EQ(set.model.primaries.name, "ebu");
    EXPECT_EQ(set.model.transfer, Transfer::linear);
    EXPECT_TRUE(set.classes[1].complementary);
    EXPECT_DOUBLE_EQ(set.classes[1].min_nm, 535.0);
    EXPECT_EQ(set.classes[0].display_srgb[1], 20);
}

TEST(MarkerColoursFile, MalformedFilesNameTheFileAndTheProblem) {
    EXPECT_NE(message_of("{").find("colours.json: byte"), std::string::npos) << message_of("{");
    EXPECT_NE(message_of(R"({"format": "x", "version": 1, "classes": []})").find("huecap-marker-colours"), std::string::npos);
    EXPECT_NE(message_of(R"({"format": "huecap-marker-colours", "version": 2, "classes": []})").find("version"),
              std::string::npos);
    std::string s = kValid;
    EXPECT_NE(message_of(std::string(s).replace(s.find("\"min_purity\": 0.5"), 17, "\"min_purity\": \"high\""))
                  .find("classes[0]: expected a number 'min_purity'"),
              std::string::npos);
    EXPECT_NE(message_of(std::string(s).replace(s.find("[220, 20, 20]"), 13, "[220, 20]")).find("display_srgb"),
              std::string::npos);
    EXPECT_NE(message_of(std::string(s).replace(s.find("[600, 700]"), 10, "[300, 700]")).find("380..780"), std::string::npos);
    EXPECT_NE(message_of(std::string(s).replace(s.find("\"ebu\""), 5, "\"adobe\"")).find("colour_model"), std::string::npos);
    const std::string purple = "\"complementary_nm\": [535, 560]";
    EXPECT_NE(message_of(std::string(s).replace(s.find(purple), purple.size(), "\"wavelength_nm\": [650, 720]")).find("overlaps"),
              std::string::npos);
    EXPECT_THROW(load_marker_colours("/nonexistent/colours.json"), Error);
}

TEST(MarkerColoursFile, LoadsFromAFile) {
    const auto dir = huecap::test::scratch_dir("marker_colours_file");
    const auto path = dir / "colours.json";
    std::ofstream(path) << kValid;
    EXPECT_EQ(load_marker_colours(path).classes.size(), 2u);
}

// Inputs tests/fuzz/fuzz_marker_colours found escaping as nlohmann exceptions (or accepted).
TEST(MarkerColoursFile, FuzzFoundInputsGiveParseErrors) {
    const std::string s = kValid;
    auto with = [&](const std::string& from, const std::string& to) {
        return std::string(s).replace(s.find(from), from.size(), to);
    };
    // json::value() threw type_error for a "format" or "primaries" that is not a string, and for
    // a colour_model that is not an object.
    EXPECT_NE(message_of(with("\"huecap-marker-colours\"", "1")).find("huecap-marker-colours"), std::string::npos);
    EXPECT_NE(message_of(with("\"ebu\"", "7")).find("colours.json: colour_model.primaries: expected a string"),
              std::string::npos) << message_of(with("\"ebu\"", "7"));
    EXPECT_NE(message_of(with(R"({"primaries": "ebu", "transfer": "linear"})", "[]"))
                  .find("colours.json: colour_model: expected an object"),
              std::string::npos);
    // A number beyond double range was out_of_range; version 4294967297 read as 1.
    EXPECT_NE(message_of(with("0.5", "1e400")).find("colours.json: malformed JSON"), std::string::npos);
    EXPECT_NE(message_of(with("\"version\": 1", "\"version\": 4294967297")).find("version"), std::string::npos);
    EXPECT_EQ(message_of(s), "");
}
