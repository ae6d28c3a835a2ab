// The one unit reader and the one "WxH" reader (io/units.hpp, io/size_text.hpp), over families
// of spellings: every unit name with and without spaces, case and bare numbers, and the
// malformed neighbours of each good size.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "huecap/error.hpp"
#include "huecap/io/size_text.hpp"
#include "huecap/io/units.hpp"

using namespace huecap;

TEST(Units, EveryNameAndItsSpellingsGiveOneFactor) {
    const std::pair<const char*, double> names[] = {
        {"m", 1.0},          {"metres", 1.0},       {"Meters", 1.0},  {"cm", 0.01}, {"CENTIMETRES", 0.01},
        {"mm", 0.001},       {"millimeters", 0.001}, {"in", 0.0254},  {"inch", 0.0254},
        {"cmu", 0.0254 / 0.45}};
    for (const auto& [name, metres] : names) {
        ASSERT_TRUE(metres_per_unit(name)) << name;
        EXPECT_DOUBLE_EQ(*metres_per_unit(name), metres) << name;
        for (const std::string& text : {std::string("2.5") + name, std::string("2.5 ") + name,
                                       std::string(" +2.5") + name + " ", std::string("25e-1") + name})
            EXPECT_NEAR(parse_length_m(text, "--length"), 2.5 * metres, 1e-12) << text;
    }
    EXPECT_DOUBLE_EQ(parse_length_m("30", "--square"), 0.03);          // bare numbers: the default unit
    EXPECT_DOUBLE_EQ(parse_length_m("1.5", "--height", "m"), 1.5);
    EXPECT_FALSE(metres_per_unit("furlong"));
    EXPECT_EQ(canonical_unit_name("Millimetres"), "mm");
}

TEST(Units, RefusesWhatIsNotAPositiveLength) {
    for (const char* bad : {"", "mm", "-25mm", "0mm", "25 furlongs", "25m m", "2,5mm", "nan", "inf", "1e999mm",
                            "25mmx", "x25mm"}) {
        try {
            parse_length_m(bad, "--square");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--square '"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("expected a positive length"), std::string::npos) << e.what();
        }
    }
}

TEST(SizeText, ReadsSizesWithSeparatorsSpacesAndUnits) {
    for (const char* text : {"640x480", "640X480", " 640 x 480 ", "+640x+480"}) {
        int w = 0, h = 0;
        parse_whole_size(text, "--size", "640x480", 8192, w, h);
        EXPECT_EQ(w, 640) << text;
        EXPECT_EQ(h, 480) << text;
    }
    const SizeText sensor = parse_size("4.8x3.6mm", "--sensor", "4.8x3.6mm");
    EXPECT_DOUBLE_EQ(sensor.width, 4.8);
    EXPECT_DOUBLE_EQ(sensor.height, 3.6);
    EXPECT_EQ(sensor.unit, "mm");
    EXPECT_EQ(parse_size("4.8 x 3.6 cm", "--sensor", "4.8x3.6mm").unit, "cm");
    EXPECT_EQ(parse_size("4.8x3.6", "--sensor", "4.8x3.6mm").unit, "");
}

TEST(SizeText, RefusesMalformedSizesNamingTheOptionAndAnExample) {
    for (const char* bad : {"", "640", "640x", "x480", "640x480x3", "640*480", "-640x480", "640x0", "640by480",
                            "640.5x480", "9000x480", "640x480px", "axb"}) {
        int w = 0, h = 0;
        try {
            parse_whole_size(bad, "--size", "1280x720", 8192, w, h);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--size '"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("1280x720"), std::string::npos) << e.what();
        }
    }
}
