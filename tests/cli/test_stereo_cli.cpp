// huecap rig, huecap calibrate and huecap capture from the command line: output, exit codes, errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/io/read.hpp"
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

TEST(RigCli, NewAndPose) {
    const auto dir = scratch_dir("rig_cli_new");
    const auto rig = dir / "rig.json";
    const CommandResult made = run_command(huecap_cmd("rig new --baseline 30cm --focal 6mm --sensor 6.4x4.8mm --size 1280x960 "
                                                      "--height 1.25 --tilt 4 -o " + shell_quote(rig.string())));
    ASSERT_EQ(made.exit_code, 0) << made.output;
    // K = f N / alpha b = 6 * 1280 / 6.4 * 300 = 360000 px mm.
    const CommandResult table = run_command(huecap_cmd("rig table --from 1 --to 3 --rig " + shell_quote(rig.string())));
    ASSERT_EQ(table.exit_code, 0) << table.output;
    EXPECT_EQ(table_rows(table.output).at(3), 120000);
    const CommandResult show = run_command(huecap_cmd("rig show --rig " + shell_quote(rig.string())));
    EXPECT_NE(show.output.find("rig centre at (0.000, 1.250, 0.000) m, looking along (0.000, -0.070, -0.998)"),
              std::string::npos) << show.output;
    const CommandResult placed = run_command(huecap_cmd("rig pose --height 0.9 --rig " + shell_quote(rig.string()) + " -o " +
                                                        shell_quote(rig.string())));
    ASSERT_EQ(placed.exit_code, 0) << placed.output;
    EXPECT_NE(run_command(huecap_cmd("rig show --rig " + shell_quote(rig.string()))).output.find("(0.000, 0.900, 0.000)"),
              std::string::npos);
    const CommandResult bad = run_command(huecap_cmd("rig new --sensor 6.4 -o " + shell_quote((dir / "bad.json").string())));
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("--sensor '6.4'"), std::string::npos) << bad.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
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

// huecap capture on a short synthetic take (huecap synth, PNG sequences): the real detector,
// link table and tracker through the command line.
class CaptureCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // CTest runs each test of this suite in its own process, in parallel: one take each.
        take_ = new std::filesystem::path(scratch_dir("capture_cli_take_" + std::to_string(::getpid())));
        const CommandResult synth = run_command(huecap_cmd("synth builtin:walk --seconds 0.5 --png --supersample 1 -o " +
                                                           shell_quote(take_->string())));
        synth_ok_ = synth.exit_code == 0;
        synth_output_ = synth.output;
    }
    static void TearDownTestSuite() {
        delete take_;
        take_ = nullptr;
    }
    void SetUp() override {
#ifdef HUECAP_HAVE_RENDER
        ASSERT_TRUE(synth_ok_) << "huecap synth failed: " << synth_output_;
#else
        if (!synth_ok_) GTEST_SKIP() << "huecap synth is not in this build (HUECAP_BUILD_RENDER=OFF)";
#endif
    }
    static std::filesystem::path* take_;
    static bool synth_ok_;
    static std::string synth_output_;
};
std::filesystem::path* CaptureCli::take_ = nullptr;
bool CaptureCli::synth_ok_ = false;
std::string CaptureCli::synth_output_;

TEST_F(CaptureCli, LabelsTheSyntheticWalk) {
    const auto out = scratch_dir("capture_cli_out");
    const auto markers = out / "markers.trc";
    const auto debug = out / "debug";
    const CommandResult r = run_command(huecap_cmd(
        "capture --left " + shell_quote((*take_ / "left").string()) + " --right " +
        shell_quote((*take_ / "right" / "*.png").string()) + " --rig " + shell_quote((*take_ / "rig.json").string()) +
        " --markerset paper15 --debug-frames " + shell_quote(debug.string()) + " --debug-count 1 --report " +
        shell_quote((out / "report.json").string()) + " -o " + shell_quote(markers.string())));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The label report: one entry per marker worn, labelled + unlabelled frames = the take's.
    const std::string report = huecap::read_file(out / "report.json");
    EXPECT_NE(report.find("\"format\": \"huecap-label-report\""), std::string::npos) << report;
    EXPECT_NE(report.find("\"swaps_repaired\""), std::string::npos) << report;
    EXPECT_EQ(report.find("l_toe"), std::string::npos) << report;
    EXPECT_NE(r.output.find("frames: 16 at 30 frames/s"), std::string::npos) << r.output;
    double per_frame = 0;
    int of = 0;
    const auto at = r.output.find("markers found per frame: ");
    ASSERT_NE(at, std::string::npos) << r.output;
    std::sscanf(r.output.c_str() + at, "markers found per frame: %lf of %d", &per_frame, &of);
    EXPECT_EQ(of, 16);  // the optional toes, never worn, are left out
    EXPECT_GE(per_frame, 12.0);
    EXPECT_NE(r.output.find("mean row mismatch: "), std::string::npos);
    for (const char* f : {"frame00001_left_classes.png", "frame00001_left_centres.png", "frame00001_right_centres.png",
                          "frame00001_labels.png"})
        EXPECT_TRUE(std::filesystem::exists(debug / f)) << f;

    // Against the truth: every labelled sample nearer its own marker than any other, and the
    // error well inside the eq. 11 depth step at 6 m (about 140 mm).
    const huecap::MarkerSequence got = huecap::read_markers(markers);
    const huecap::MarkerSequence truth = huecap::read_markers(*take_ / "truth_markers.trc");
    ASSERT_EQ(got.frame_count(), truth.frame_count());
    double sum_sq = 0;
    int n = 0, swapped = 0;
    for (int f = 0; f < got.frame_count(); ++f)
        for (int m = 0; m < got.marker_count(); ++m) {
            if (got.is_missing(f, m) || got.names[static_cast<std::size_t>(m)][0] == '*') continue;  // unlabelled
            const int own = truth.find(got.names[static_cast<std::size_t>(m)]);
            ASSERT_GE(own, 0);
            const double e = (got.at(f, m) - truth.at(f, own)).norm();
            for (int o = 0; o < truth.marker_count(); ++o)
                if (o != own && (got.at(f, m) - truth.at(f, o)).norm() < 0.5 * e) ++swapped;
            sum_sq += e * e;
            ++n;
        }
    const double rms = std::sqrt(sum_sq / std::max(1, n));
    std::printf("capture CLI: %d samples, 3-D RMS %.1f mm, %d nearer another marker\n", n, 1000 * rms, swapped);
    EXPECT_EQ(swapped, 0);
    EXPECT_LT(rms, 0.07);
}

TEST_F(CaptureCli, BadInputsFailClearly) {
    const auto out = scratch_dir("capture_cli_bad");
    const std::string views = " --left " + shell_quote((*take_ / "left").string()) + " --right " +
                              shell_quote((*take_ / "right").string());
    const std::string rig = " --rig " + shell_quote((*take_ / "rig.json").string());
    const CommandResult ext = run_command(huecap_cmd("capture" + views + rig + " -o " + shell_quote((out / "m.bvh").string())));
    EXPECT_EQ(ext.exit_code, 1);
    EXPECT_NE(ext.output.find("capture writes .trc, .c3d or .csv"), std::string::npos) << ext.output;
    const CommandResult no_rig = run_command(huecap_cmd("capture" + views + " --rig /nonexistent/rig.json -o " +
                                                        shell_quote((out / "m.trc").string())));
    EXPECT_EQ(no_rig.exit_code, 1);
    EXPECT_NE(no_rig.output.find("/nonexistent/rig.json"), std::string::npos) << no_rig.output;
    const CommandResult empty = run_command(huecap_cmd("capture --left " + shell_quote(out.string()) + " --right " +
                                                       shell_quote(out.string()) + rig + " -o " +
                                                       shell_quote((out / "m.trc").string())));
    EXPECT_EQ(empty.exit_code, 1);
    EXPECT_NE(empty.output.find("no images"), std::string::npos) << empty.output;
    const CommandResult set = run_command(huecap_cmd("capture" + views + rig + " --markerset nosuchset -o " +
                                                     shell_quote((out / "m.trc").string())));
    EXPECT_EQ(set.exit_code, 1);
    EXPECT_NE(set.output.find("nosuchset"), std::string::npos) << set.output;
    // A rig for another image size.
    std::ofstream(out / "small.json") << "{\"format\": \"huecap-rig\", \"version\": 1, \"model\": \"parallel\", "
                                         "\"parallel\": {\"baseline_mm\": 240, \"focal_mm\": 8, \"sensor_width_mm\": 4.8, "
                                         "\"sensor_height_mm\": 3.6, \"width\": 320, \"height\": 240}}";
    const CommandResult size = run_command(huecap_cmd("capture" + views + " --rig " + shell_quote((out / "small.json").string()) +
                                                      " -q -o " + shell_quote((out / "m.trc").string())));
    EXPECT_EQ(size.exit_code, 1);
    EXPECT_NE(size.output.find("but the rig is 320x240"), std::string::npos) << size.output;
    EXPECT_FALSE(std::filesystem::exists(out / "m.trc"));
    // Views of different lengths: both named, nothing written.
    const auto short_left = out / "short_left";
    std::filesystem::create_directories(short_left);
    std::vector<std::filesystem::path> frames;
    for (const auto& e : std::filesystem::directory_iterator(*take_ / "left")) frames.push_back(e.path());
    std::sort(frames.begin(), frames.end());
    ASSERT_GE(frames.size(), 3u);
    for (std::size_t i = 0; i + 1 < frames.size(); ++i)
        std::filesystem::copy_file(frames[i], short_left / frames[i].filename(), std::filesystem::copy_options::overwrite_existing);
    const CommandResult lengths = run_command(huecap_cmd("capture --left " + shell_quote(short_left.string()) + " --right " +
                                                         shell_quote((*take_ / "right").string()) + rig + " -q -o " +
                                                         shell_quote((out / "m.trc").string())));
    EXPECT_EQ(lengths.exit_code, 1);
    EXPECT_NE(lengths.output.find("right view (" + (*take_ / "right").string() + ") has more frames"), std::string::npos)
        << lengths.output;
    EXPECT_NE(lengths.output.find(short_left.string()), std::string::npos) << lengths.output;
    EXPECT_FALSE(std::filesystem::exists(out / "m.trc"));
    // One view given twice: no disparity, no marker captured: an error, not an empty file.
    const CommandResult none = run_command(huecap_cmd("capture --left " + shell_quote((*take_ / "left").string()) +
                                                      " --right " + shell_quote((*take_ / "left").string()) + rig +
                                                      " -q -o " + shell_quote((out / "m.trc").string())));
    EXPECT_EQ(none.exit_code, 1);
    EXPECT_NE(none.output.find("no marker was captured"), std::string::npos) << none.output;
    EXPECT_FALSE(std::filesystem::exists(out / "m.trc"));
}

// huecap capture from MP4 views (decoded in-process, ffmpeg_decoder.hpp): the take's markers
// found as from its frames, views of different lengths refused, a broken file named, and
// nothing of ffmpeg's own on the terminal.
class CaptureVideoCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        take_ = new std::filesystem::path(scratch_dir("capture_video_take_" + std::to_string(::getpid())));
        short_ = new std::filesystem::path(*take_ / "short_right.mp4");  // the first 10 frames of the right view
        synth_ok_ = run_command(huecap_cmd("synth builtin:walk --seconds 0.5 -o " + shell_quote(take_->string()))).exit_code == 0 &&
                    run_command("ffmpeg -nostdin -loglevel error -y -i " + shell_quote((*take_ / "right.mp4").string()) +
                                " -frames:v 10 -c copy " + shell_quote(short_->string())).exit_code == 0;
    }
    static void TearDownTestSuite() {
        delete take_;
        delete short_;
        take_ = short_ = nullptr;
    }
    void SetUp() override {
#ifdef HUECAP_HAVE_RENDER
        ASSERT_TRUE(synth_ok_) << "huecap synth failed";
#else
        if (!synth_ok_) GTEST_SKIP() << "huecap synth is not in this build (HUECAP_BUILD_RENDER=OFF)";
#endif
    }
    // The take, filmed by synth: 16 frames.
    static std::string views(const std::filesystem::path& left, const std::filesystem::path& right) {
        return " --left " + shell_quote(left.string()) + " --right " + shell_quote(right.string()) + " --rig " +
               shell_quote((*take_ / "rig.json").string());
    }
    static std::filesystem::path* take_;
    static std::filesystem::path* short_;
    static bool synth_ok_;
};
std::filesystem::path* CaptureVideoCli::take_ = nullptr;
std::filesystem::path* CaptureVideoCli::short_ = nullptr;
bool CaptureVideoCli::synth_ok_ = false;

TEST_F(CaptureVideoCli, CapturesTheTakeWithProgress) {
    const auto out = scratch_dir("capture_video_out") / "markers.trc";
    const CommandResult r = run_command(huecap_cmd("capture" + views(*take_ / "left.mp4", *take_ / "right.mp4") + " -o " +
                                                   shell_quote(out.string())));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("frames: 16 at 30 frames/s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("16/16 frames"), std::string::npos) << "no progress bar:\n" << r.output;
    double per_frame = 0;
    const auto at = r.output.find("markers found per frame: ");
    ASSERT_NE(at, std::string::npos) << r.output;
    std::sscanf(r.output.c_str() + at, "markers found per frame: %lf", &per_frame);
    EXPECT_GE(per_frame, 14.0) << r.output;
    const huecap::MarkerSequence got = huecap::read_markers(out);
    EXPECT_EQ(got.frame_count(), 16);
}

TEST_F(CaptureVideoCli, ViewsOfDifferentLengthsAndBrokenFilesFailClearly) {
    const auto dir = scratch_dir("capture_video_bad");
    const auto out = dir / "m.trc";
    const CommandResult lengths = run_command(huecap_cmd("capture" + views(*take_ / "left.mp4", *short_) +
                                                         " -q -o " + shell_quote(out.string())));
    EXPECT_EQ(lengths.exit_code, 1);
    EXPECT_NE(lengths.output.find("left view (" + (*take_ / "left.mp4").string() + ") has more frames"), std::string::npos)
        << lengths.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    // Not a video, and a video cut short: one line, ours, naming the file.
    std::ofstream(dir / "text.mp4") << "this is not a video";
    const std::string whole = huecap::read_file(*take_ / "right.mp4");
    std::ofstream(dir / "cut.mp4", std::ios::binary) << whole.substr(0, whole.size() / 3);
    for (const char* broken : {"text.mp4", "cut.mp4"}) {
        SCOPED_TRACE(broken);
        const CommandResult r = run_command(huecap_cmd("capture" + views(*take_ / "left.mp4", dir / broken) + " -q -o " +
                                                       shell_quote(out.string())));
        EXPECT_EQ(r.exit_code, 1) << r.output;
        EXPECT_EQ(r.output.rfind("huecap: error: ", 0), 0u) << r.output;
        EXPECT_NE(r.output.find((dir / broken).string()), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "more than our error line:\n" << r.output;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}
