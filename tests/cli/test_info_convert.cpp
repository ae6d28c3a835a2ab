// `huecap info` and `huecap convert`, run as the real executable: exit codes, the --json
// summary, conversions checked by reading their output with the library, and failures that
// leave no output file behind.
#include <nlohmann/json.hpp>

#include <fstream>

#include "huecap/atomic_file.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/read.hpp"
#include "huecap/io/trc.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using huecap::test::CommandResult;
using huecap::test::run_command;

CommandResult huecap(const std::vector<std::string>& args) {
    return run_command(huecap::test::huecap_command_line(args));
}

// stdout only, for JSON (notes go to stderr).
nlohmann::json info_json(const std::vector<std::string>& args) {
    std::vector<std::string> command{"info"};
    command.insert(command.end(), args.begin(), args.end());
    const CommandResult r = run_command(huecap::test::huecap_command_line(command) + " --json 2>/dev/null");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
}

std::vector<std::string> folder_listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(InfoCommand, JsonForEveryTrcHasTheDocumentedCounts) {
    struct Fact {
        const char* file;
        int frames;
        double rate;
        int markers;
    };
    for (const Fact& f : {Fact{"trc/subject01_walk1.trc", 151, 60, 41}, Fact{"trc/subject01_static.trc", 300, 60, 49},
                          Fact{"trc/motek_T_pose_cmu41.trc", 89, 30, 41}}) {
        SCOPED_TRACE(f.file);
        HUECAP_REQUIRE_DATA(path, f.file);
        const nlohmann::json j = info_json({path.string()});
        EXPECT_EQ(j.at("format"), "trc");
        EXPECT_EQ(j.at("frames"), f.frames);
        EXPECT_DOUBLE_EQ(j.at("rate").get<double>(), f.rate);
        EXPECT_EQ(j.at("markers"), f.markers);
        EXPECT_EQ(j.at("units"), "mm");
        EXPECT_EQ(j.at("up_axis"), "Y");
        EXPECT_EQ(j.at("first_frame"), 1);
        EXPECT_NEAR(j.at("duration").get<double>(), f.frames / f.rate, 1e-9);
        EXPECT_EQ(j.at("missing_per_marker").size(), static_cast<std::size_t>(f.markers));
        EXPECT_EQ(j.at("missing_samples"), 0);
    }
}

TEST(InfoCommand, JsonForBvhNamesJointsAndTheUnitQuestion) {
    HUECAP_REQUIRE_DATA(path, "bvh/cmu_131_01.bvh");
    const nlohmann::json j = info_json({path.string()});
    EXPECT_EQ(j.at("format"), "bvh");
    EXPECT_EQ(j.at("frames"), 994);
    EXPECT_DOUBLE_EQ(j.at("rate").get<double>(), 120.0);
    EXPECT_EQ(j.at("joints"), 31);
    EXPECT_EQ(j.at("end_sites"), 7);
    EXPECT_EQ(j.at("units"), "unspecified");
    EXPECT_EQ(j.at("units_guess"), "cmu");
    EXPECT_EQ(j.at("rotation_orders").at("ZXY").get<int>() + j.at("rotation_orders").at("ZYX").get<int>(), 31);
    const nlohmann::json cmu = info_json({path.string(), "--input-units", "cmu"});
    EXPECT_EQ(cmu.at("units"), "cmu");
    EXPECT_NEAR(cmu.at("rest_height").get<double>(), j.at("rest_height").get<double>() * 0.0254 / 0.45, 1e-9);
}

TEST(InfoCommand, BuiltInMotionsAreInMetres) {
    const nlohmann::json j = info_json({"builtin:walk"});
    EXPECT_EQ(j.at("format"), "builtin");
    EXPECT_EQ(j.at("units"), "m");
    EXPECT_GT(j.at("joints").get<int>(), 10);
    EXPECT_GT(j.at("frames").get<int>(), 0);
    EXPECT_FALSE(j.contains("units_guess"));
}

TEST(InfoCommand, TextSummaryAndMissingSamples) {
    const fs::path dir = huecap::test::scratch_dir("info_text");
    huecap::write_file_atomically(dir / "gaps.csv",
                                  "# rate=50\nframe,time,A_x,A_y,A_z,B_x,B_y,B_z\n"
                                  "3,0,1,2,3,,,\n4,0.02,1,2,3,4,5,6\n5,0.04,,,,,,\n");
    const CommandResult r = huecap({"info", (dir / "gaps.csv").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("frames     3 (first frame 3)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("rate       50 Hz"), std::string::npos);
    EXPECT_NE(r.output.find("missing 3 of 6 samples"), std::string::npos);
    const nlohmann::json j = info_json({(dir / "gaps.csv").string()});
    EXPECT_EQ(j.at("missing_per_marker").at("A"), 1);
    EXPECT_EQ(j.at("missing_per_marker").at("B"), 2);
}

TEST(InfoCommand, BadInputFailsWithTheLine) {
    const fs::path dir = huecap::test::scratch_dir("info_bad");
    huecap::write_file_atomically(dir / "broken.bvh", "HIERARCHY\nROOT A\n{\nOFFSET 0 0 zero\n}\n");
    CommandResult r = huecap({"info", (dir / "broken.bvh").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("huecap: error: " + (dir / "broken.bvh").string() + ": line 4:"), std::string::npos)
        << r.output;
    r = huecap({"info", (dir / "absent.trc").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("absent.trc"), std::string::npos);
    r = huecap({"info", (dir / "notes.txt").string()});
    EXPECT_EQ(r.exit_code, 1);
    r = huecap({"info"});
    EXPECT_NE(r.exit_code, 0);
}

TEST(ConvertCommand, BvhToBvhCsvAndGlb) {
    HUECAP_REQUIRE_DATA(path, "bvh/cmu_131_01.bvh");
    const fs::path dir = huecap::test::scratch_dir("convert_bvh");
    const double cmu = 0.0254 / 0.45;
    CommandResult r = huecap({"convert", path.string(), (dir / "metres.bvh").string(), "--input-units", "cmu"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = huecap({"convert", path.string(), (dir / "cm.bvh").string(), "--input-units", "cmu", "--units", "cm"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = huecap({"convert", path.string(), (dir / "half.bvh").string(), "--input-scale", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const huecap::Clip half = huecap::read_bvh(dir / "half.bvh");
    EXPECT_NEAR(half.skeleton.rest_height(), 0.5 * huecap::read_bvh(path).skeleton.rest_height(), 1e-6);
    const huecap::Clip source = huecap::read_bvh(path, {cmu});
    const huecap::Clip metres = huecap::read_bvh(dir / "metres.bvh");
    const huecap::Clip cm = huecap::read_bvh(dir / "cm.bvh", {0.01});
    ASSERT_EQ(metres.frame_count(), 994);
    const double height = source.skeleton.rest_height();
    for (int f = 0; f < source.frame_count(); f += 97) {
        const auto a = huecap::world_positions(source, f);
        const auto b = huecap::world_positions(metres, f);
        const auto c = huecap::world_positions(cm, f);
        for (std::size_t k = 0; k < a.size(); ++k) {
            EXPECT_LT((a[k] - b[k]).norm(), 1e-5 * height);
            EXPECT_LT((a[k] - c[k]).norm(), 1e-5 * height);
        }
    }

    // World joint positions as CSV: the joint names become the columns.
    r = huecap({"convert", (dir / "metres.bvh").string(), (dir / "joints.csv").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const huecap::MarkerSequence joints = huecap::read_markers_csv(dir / "joints.csv");
    ASSERT_EQ(joints.marker_count(), 31);
    EXPECT_EQ(joints.names[0], "Hips");
    EXPECT_DOUBLE_EQ(joints.rate, 120.0);
    const auto p = huecap::world_positions(metres, 500);
    for (int k = 0; k < 31; ++k) EXPECT_LT((joints.at(500, k).cast<double>() - p[k]).norm(), 1e-6);

    r = huecap({"convert", (dir / "metres.bvh").string(), (dir / "body.glb").string(), "--mesh", "none"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream glb(dir / "body.glb", std::ios::binary);
    char magic[4] = {};
    glb.read(magic, 4);
    EXPECT_EQ(std::string(magic, 4), "glTF");
    EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"body.glb", "cm.bvh", "half.bvh", "joints.csv", "metres.bvh"}));
}

TEST(ConvertCommand, MarkerFilesBetweenTrcAndCsvExactly) {
    HUECAP_REQUIRE_DATA(path, "trc/subject01_walk1.trc");
    const fs::path dir = huecap::test::scratch_dir("convert_markers");
    ASSERT_EQ(huecap({"convert", path.string(), (dir / "walk.csv").string()}).exit_code, 0);
    ASSERT_EQ(huecap({"convert", (dir / "walk.csv").string(), (dir / "walk.trc").string()}).exit_code, 0);
    const huecap::MarkerSequence a = huecap::read_trc(path);
    const huecap::MarkerSequence b = huecap::read_markers(dir / "walk.trc");
    EXPECT_EQ(b.names, a.names);
    EXPECT_EQ(b.rate, a.rate);
    EXPECT_EQ(b.positions, a.positions);
}

TEST(ConvertCommand, ConversionsThatNeedASolverOrMakeNoSenseAreRefused) {
    HUECAP_REQUIRE_DATA(bvh, "bvh/cmu_131_01.bvh");
    const fs::path trc = bvh.parent_path().parent_path() / "trc" / "subject01_walk1.trc";
    const fs::path dir = huecap::test::scratch_dir("convert_refused");
    CommandResult r = huecap({"convert", trc.string(), (dir / "walk.bvh").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("huecap solve"), std::string::npos) << r.output;
    r = huecap({"convert", trc.string(), (dir / "walk.glb").string()});
    EXPECT_EQ(r.exit_code, 1);
    r = huecap({"convert", bvh.string(), (dir / "walk.trc").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find(".csv"), std::string::npos) << r.output;
    r = huecap({"convert", trc.string(), (dir / "walk.csv").string(), "--input-scale", "0.01"});
    EXPECT_EQ(r.exit_code, 1);
    r = huecap({"convert", trc.string(), (dir / "walk.csv").string(), "--units", "cm"});
    EXPECT_EQ(r.exit_code, 1);
    r = huecap({"convert", bvh.string(), (dir / "walk.bvh").string(), "--units", "inch"});
    EXPECT_NE(r.exit_code, 0);
    r = huecap({"convert", bvh.string(), (dir / "walk.xyz").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(fs::is_empty(dir)) << folder_listing(dir).front();
}

TEST(ConvertCommand, MalformedInputLeavesNoOutputAndKeepsAnOldOne) {
    const fs::path dir = huecap::test::scratch_dir("convert_malformed");
    huecap::write_file_atomically(dir / "cut.trc",
                                  "PathFileType\t4\t(X/Y/Z)\tcut.trc\n"
                                  "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n30\t30\t3\t1\tmm\n"
                                  "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.033\t1\t2\t3\n");
    huecap::write_file_atomically(dir / "bad.bvh",
                                  "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n"
                                  "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n1 2\n");
    CommandResult r = huecap({"convert", (dir / "cut.trc").string(), (dir / "out.csv").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("NumFrames 3"), std::string::npos) << r.output;
    r = huecap({"convert", (dir / "bad.bvh").string(), (dir / "out.bvh").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("bad.bvh: line 11:"), std::string::npos) << r.output;
    huecap::write_file_atomically(dir / "old.glb", "old");
    r = huecap({"convert", (dir / "bad.bvh").string(), (dir / "old.glb").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(huecap::read_file(dir / "old.glb"), "old");
    EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"bad.bvh", "cut.trc", "old.glb"}));
}

}  // namespace
