// huecap rig and huecap calibrate from the command line: output, exit codes, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "support/test_support.hpp"

using namespace huecap::test;

namespace {

std::string huecap_cmd(const std::string& args) { return shell_quote(huecap_exe().string()) + " " + args + " 2>&1"; }

// "D z ..." rows of the depth table.
std::map<int, long> table_rows(const std::string& output) {
    std::map<int, long> rows;
    std::istringstream in(output);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        int d = 0;
        long z = 0;
        std::string rest;
        if ((fields >> d >> z) && !(fields >> rest).fail()) rows[d] = z;
    }
    return rows;
}

}  // namespace

TEST(RigCli, PaperTableFiveExactly) {
    const CommandResult r = run_command(huecap_cmd("rig table --paper"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = table_rows(r.output);
    ASSERT_EQ(rows.size(), 31u) << r.output;
    const std::map<int, long> printed = {{30, 8533}, {31, 8258}, {32, 8000}, {33, 7758}, {34, 7529},
                                         {57, 4491}, {58, 4414}, {59, 4339}, {60, 4267}};
    for (const auto& [d, z] : printed) EXPECT_EQ(rows.at(d), z) << "D = " << d;
    EXPECT_NE(r.output.find("256000 px mm"), std::string::npos);
    // The eq. 11 step at 30 px, as the paper quotes it.
    EXPECT_NE(r.output.find("      30       8533              275"), std::string::npos) << r.output;
}

TEST(RigCli, RangeAndErrors) {
    const CommandResult r = run_command(huecap_cmd("rig table --paper --from 1 --to 3"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = table_rows(r.output);
    EXPECT_EQ(rows.at(1), 256000);
    EXPECT_EQ(rows.at(2), 128000);
    EXPECT_EQ(rows.at(3), 85333);
    EXPECT_NE(run_command(huecap_cmd("rig table")).exit_code, 0);
    EXPECT_NE(run_command(huecap_cmd("rig table --paper --rig x.json")).exit_code, 0);
    const CommandResult missing = run_command(huecap_cmd("rig table --rig /nonexistent/rig.json"));
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.output.find("huecap: error: cannot open /nonexistent/rig.json"), std::string::npos) << missing.output;
    const auto dir = scratch_dir("rig_cli_errors");
    std::ofstream(dir / "old.json") << "{\"format\": \"huecap-rig\", \"version\": 0, \"model\": \"parallel\"}";
    const CommandResult old = run_command(huecap_cmd("rig show --rig " + shell_quote((dir / "old.json").string())));
    EXPECT_EQ(old.exit_code, 1);
    EXPECT_NE(old.output.find("version 0 is not supported"), std::string::npos) << old.output;
}

TEST(CalibrateCli, OpenCvChessboardPairs) {
    HUECAP_REQUIRE_DATA(data, "calib/opencv_stereo_chessboard");
    const auto dir = scratch_dir("calibrate_cli");
    const auto rig = dir / "rig.json";
    const CommandResult r = run_command(huecap_cmd("calibrate --left " + shell_quote((data / "left*.jpg").string()) +
                                               " --right " + shell_quote((data / "right*.jpg").string()) +
                                               " --board 9x6 --square 25mm -o " + shell_quote(rig.string())));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("pairs used: 13 of 13"), std::string::npos) << r.output;
    double rms = 0, baseline_mm = 0, squares = 0;
    const auto at = r.output.find("RMS reprojection error: stereo ");
    ASSERT_NE(at, std::string::npos);
    std::sscanf(r.output.c_str() + at, "RMS reprojection error: stereo %lf", &rms);
    const auto b = r.output.find("baseline ");
    ASSERT_NE(b, std::string::npos);
    std::sscanf(r.output.c_str() + b, "baseline %lf mm (%lf squares)", &baseline_mm, &squares);
    EXPECT_GE(rms, 0.35);
    EXPECT_LE(rms, 0.55);
    EXPECT_NEAR(squares, 3.3, 0.15);
    EXPECT_NEAR(baseline_mm, squares * 25, 0.1);
    // The written rig loads and reports the same calibration.
    const CommandResult show = run_command(huecap_cmd("rig show --rig " + shell_quote(rig.string())));
    ASSERT_EQ(show.exit_code, 0) << show.output;
    EXPECT_NE(show.output.find("calibrated rig: 640 x 480 px"), std::string::npos) << show.output;
}

TEST(CalibrateCli, BadInputs) {
    const auto dir = scratch_dir("calibrate_cli_bad");
    const auto out = dir / "rig.json";
    const std::string o = " -o " + shell_quote(out.string());
    const CommandResult empty = run_command(huecap_cmd("calibrate --left " + shell_quote(dir.string()) + " --right " +
                                                   shell_quote(dir.string()) + " --square 25mm" + o));
    EXPECT_EQ(empty.exit_code, 1);
    EXPECT_NE(empty.output.find("no images"), std::string::npos) << empty.output;
    EXPECT_NE(run_command(huecap_cmd("calibrate --left a --right b -o x.json")).exit_code, 0);  // no --square
    const CommandResult square = run_command(huecap_cmd("calibrate --left a --right b --square 25furlongs" + o));
    EXPECT_EQ(square.exit_code, 1);
    EXPECT_NE(square.output.find("--square '25furlongs'"), std::string::npos) << square.output;
    EXPECT_FALSE(std::filesystem::exists(out));

    HUECAP_REQUIRE_DATA(data, "calib/opencv_stereo_chessboard");
    // Unequal counts.
    const CommandResult counts = run_command(huecap_cmd("calibrate --left " + shell_quote((data / "left0[1-3].jpg").string()) +
                                                    " --right " + shell_quote((data / "right0[1-2].jpg").string()) +
                                                    " --square 25mm" + o));
    EXPECT_EQ(counts.exit_code, 1);
    EXPECT_NE(counts.output.find("3 left images"), std::string::npos) << counts.output;
    // A board size the images do not show: every pair rejected, then a clear error, no file.
    const CommandResult wrong = run_command(huecap_cmd("calibrate --left " + shell_quote((data / "left0[1-3].jpg").string()) +
                                                   " --right " + shell_quote((data / "right0[1-3].jpg").string()) +
                                                   " --board 12x11 --square 25mm" + o));
    EXPECT_EQ(wrong.exit_code, 1);
    EXPECT_NE(wrong.output.find("board not found"), std::string::npos) << wrong.output;
    EXPECT_NE(wrong.output.find("at least 3 image pairs, found it in 0"), std::string::npos) << wrong.output;
    EXPECT_FALSE(std::filesystem::exists(out));
}
