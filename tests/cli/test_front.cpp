// The huecap front and the programs behind it (src/cli/program.hpp): every subcommand is listed
// and answers --help; the light commands load none of the heavy libraries (checked with the
// dynamic loader's own report, LD_DEBUG=libs, so libraries opened later count too); a command
// naming an FBX/glTF file still works, in huecap-import; a front without its programs says which
// one is missing; --version stays small.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using huecap::test::CommandResult;
using huecap::test::huecap_command_line;
using huecap::test::huecap_exe;
using huecap::test::run_command;
using huecap::test::shell_quote;


CommandResult run_huecap(const std::vector<std::string>& args) { return run_command(huecap_command_line(args)); }

// The shared libraries the dynamic loader initialised while the command ran (every process of
// it: the front and the program it hands over to), one file name each.
std::set<std::string> loaded_libraries(const std::vector<std::string>& args, int* exit_code = nullptr) {
    const CommandResult r = run_command("{ LD_DEBUG=libs " + huecap_command_line(args) + " 2>&1 >/dev/null; }");
    if (exit_code) *exit_code = r.exit_code;
    std::set<std::string> libs;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t at = line.find("calling init: ");
        if (at != std::string::npos) libs.insert(fs::path(line.substr(at + 14)).filename().string());
    }
    return libs;
}

const char* const kHeavy[] = {"libopencv", "libOSMesa", "libLLVM", "libgdal", "libavcodec", "libavformat",
                              "libassimp", "libgstreamer"};

void expect_none_heavy(const std::set<std::string>& libs, const std::vector<const char*>& heavy) {
    EXPECT_FALSE(libs.empty()) << "LD_DEBUG reported no libraries at all";
    for (const std::string& lib : libs)
        for (const char* h : heavy) EXPECT_NE(lib.rfind(h, 0), 0u) << lib << " was loaded";
}

bool any_loaded(const std::set<std::string>& libs, const char* prefix) {
    for (const std::string& lib : libs)
        if (lib.rfind(prefix, 0) == 0) return true;
    return false;
}

std::vector<std::string> all_subcommands() {
    std::vector<std::string> names = {"calibrate", "rig", "capture", "info", "convert", "solve"};
#ifdef HUECAP_HAVE_RENDER
    for (const char* n : {"synth", "render", "demo"}) names.push_back(n);
#endif
    return names;
}

}  // namespace

TEST(Front, HelpListsEverySubcommandAndEachAnswersHelp) {
    const CommandResult top = run_huecap({"--help"});
    ASSERT_EQ(top.exit_code, 0) << top.output;
    for (const std::string& name : all_subcommands()) {
        SCOPED_TRACE(name);
        EXPECT_NE(top.output.find("\n  " + name + " "), std::string::npos) << top.output;
        const CommandResult help = run_huecap({name, "--help"});
        EXPECT_EQ(help.exit_code, 0) << help.output;
        EXPECT_NE(help.output.find("Usage: huecap " + name), std::string::npos) << help.output;
    }
    const CommandResult version = run_huecap({"--version"});
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_EQ(version.output, "huecap 0.1.0\n");
}

TEST(Front, BadCommandLinesFailAsBeforeWhicheverProgramParsesThem) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{}, {"nonsense"}, {"capture", "--no-such-option"}, {"info", "--no-such-option", "x"}}) {
        const CommandResult r = run_huecap(args);
        EXPECT_NE(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("Run with --help for more information."), std::string::npos) << r.output;
    }
    const CommandResult missing = run_huecap({"info", "/no/such/take.bvh"});
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_EQ(missing.output.rfind("huecap: error: ", 0), 0u) << missing.output;
    const CommandResult rig = run_huecap({"rig", "new", "--size", "640by480", "-o", "/dev/null/rig.json"});
    EXPECT_EQ(rig.exit_code, 1);
    EXPECT_NE(rig.output.find("huecap: error: --size '640by480': expected WIDTHxHEIGHT"), std::string::npos)
        << rig.output;
}

TEST(Front, LightCommandsLoadNoHeavyLibrary) {
    const fs::path dir = huecap::test::scratch_dir("front_light");
    const std::vector<const char*> heavy(std::begin(kHeavy), std::end(kHeavy));
    expect_none_heavy(loaded_libraries({"--version"}), heavy);
    expect_none_heavy(loaded_libraries({"--help"}), heavy);
    int rc = -1;
    // A motion written, converted between formats, summarised; markers likewise; all in the front.
    expect_none_heavy(loaded_libraries({"convert", "builtin:walk", (dir / "walk.bvh").string()}, &rc), heavy);
    ASSERT_EQ(rc, 0);
    for (const char* out : {"walk_cm.bvh", "walk.glb", "walk.glb", "walk.csv"}) {  // walk.glb twice: it exists then
        expect_none_heavy(loaded_libraries({"convert", (dir / "walk.bvh").string(), (dir / out).string()}, &rc), heavy);
        EXPECT_EQ(rc, 0) << out;
    }
    expect_none_heavy(loaded_libraries({"info", (dir / "walk.bvh").string()}, &rc), heavy);
    EXPECT_EQ(rc, 0);
    expect_none_heavy(loaded_libraries({"convert", (dir / "walk.csv").string(), (dir / "joints.trc").string()}, &rc),
                      heavy);
    EXPECT_EQ(rc, 0);
    // A solve (the joint positions as markers named after the joints) with a BVH --onto rig.
    expect_none_heavy(loaded_libraries({"solve", (dir / "joints.trc").string(), "--skeleton",
                                        (dir / "walk.bvh").string(), "--onto", (dir / "walk.bvh").string(), "-o",
                                        (dir / "solved.bvh").string(), "-o", (dir / "solved.glb").string(), "-q"},
                                       &rc),
                      heavy);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(fs::exists(dir / "solved.glb"));
}

TEST(Front, ProgramsLoadOnlyWhatTheirSubcommandsUse) {
    // Capture and calibration: OpenCV, but neither the renderer (OSMesa, LLVM) nor assimp.
    int rc = -1;
    const auto vision = loaded_libraries({"rig", "table", "--paper"}, &rc);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(any_loaded(vision, "libopencv_core"));
    expect_none_heavy(vision, {"libOSMesa", "libLLVM", "libassimp"});
    // A file only assimp reads goes to huecap-import, which loads assimp (and OpenCV, for
    // `solve --rig`), never the renderer.
    const fs::path dir = huecap::test::scratch_dir("front_assimp");
    ASSERT_EQ(run_huecap({"convert", "builtin:walk", (dir / "walk.glb").string()}).exit_code, 0);
    const auto import = loaded_libraries({"info", (dir / "walk.glb").string()}, &rc);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(any_loaded(import, "libassimp"));
    expect_none_heavy(import, {"libOSMesa", "libLLVM"});
    const CommandResult info = run_huecap({"info", (dir / "walk.glb").string()});
    EXPECT_EQ(info.exit_code, 0) << info.output;
    EXPECT_NE(info.output.find("GLB motion file"), std::string::npos) << info.output;
    // --onto with a glTF rig is handed over while parsing, before the solve prints anything.
    ASSERT_EQ(run_huecap({"convert", "builtin:walk", (dir / "walk.csv").string()}).exit_code, 0);
    ASSERT_EQ(run_huecap({"convert", (dir / "walk.csv").string(), (dir / "walk.trc").string()}).exit_code, 0);
    ASSERT_EQ(run_huecap({"convert", "builtin:walk", (dir / "walk.bvh").string()}).exit_code, 0);
    const CommandResult onto = run_huecap({"solve", (dir / "walk.trc").string(), "--skeleton", (dir / "walk.bvh").string(),
                                       "--onto", (dir / "walk.glb").string(), "-o", (dir / "onto.bvh").string()});
    EXPECT_EQ(onto.exit_code, 0) << onto.output;
    EXPECT_EQ(onto.output.find("markers matched"), onto.output.rfind("markers matched")) << "printed twice:\n"
                                                                                            << onto.output;
}

TEST(Front, CaptureFromVideoLoadsNoImageCodecsAndNoOpenCvVideo) {
#ifndef HUECAP_HAVE_RENDER
    GTEST_SKIP() << "huecap synth (which films the take) is not in this build";
#endif
    // Video is decoded by ffmpeg's libraries in-process; OpenCV's imgcodecs (GDAL, ...) and
    // videoio (GStreamer, ...) are loaded only when an image file is read or written.
    const fs::path dir = huecap::test::scratch_dir("front_capture_video");
    ASSERT_EQ(run_huecap({"synth", "builtin:walk", "--seconds", "0.2", "-o", (dir / "take").string()}).exit_code, 0);
    int rc = -1;
    const auto video = loaded_libraries({"capture", "--left", (dir / "take/left.mp4").string(), "--right",
                                         (dir / "take/right.mp4").string(), "--rig", (dir / "take/rig.json").string(),
                                         "--frames", "1", "-q", "-o", (dir / "m.trc").string()},
                                        &rc);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(any_loaded(video, "libavcodec"));
    expect_none_heavy(video, {"libopencv_imgcodecs", "libopencv_videoio", "libgdal", "libgstreamer", "libOSMesa",
                              "libLLVM", "libassimp"});
    // Debug images are image files: the module with the codecs is loaded for them.
    const auto debug = loaded_libraries({"capture", "--left", (dir / "take/left.mp4").string(), "--right",
                                         (dir / "take/right.mp4").string(), "--rig", (dir / "take/rig.json").string(),
                                         "--frames", "1", "-q", "--debug-frames", (dir / "debug").string(), "-o",
                                         (dir / "m.trc").string()},
                                        &rc);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(any_loaded(debug, "libopencv_imgcodecs"));
    EXPECT_TRUE(fs::exists(dir / "debug" / "frame00001_labels.png"));
}

TEST(Front, AFrontWithoutItsProgramsNamesTheMissingOne) {
    const fs::path dir = huecap::test::scratch_dir("front_alone");
    fs::copy_file(huecap_exe(), dir / "huecap");
    const CommandResult r = run_command(shell_quote((dir / "huecap").string()) + " capture --help");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("huecap: error: `huecap capture` needs the program huecap-vision"), std::string::npos)
        << r.output;
    const CommandResult light = run_command(shell_quote((dir / "huecap").string()) + " convert builtin:walk " +
                                            shell_quote((dir / "walk.bvh").string()));
    EXPECT_EQ(light.exit_code, 0) << light.output;  // the light commands need no other program
}

TEST(Front, VersionPeakMemoryIsUnder20MB) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const int devnull = ::open("/dev/null", O_WRONLY);
        dup2(devnull, 1);
        const std::string exe = huecap_exe().string();
        execl(exe.c_str(), exe.c_str(), "--version", static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    rusage usage{};
    ASSERT_EQ(wait4(child, &status, 0, &usage), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_LT(usage.ru_maxrss, 20 * 1024) << "peak resident set " << usage.ru_maxrss << " KB";
}
