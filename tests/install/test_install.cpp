// `cmake --install` into a fresh prefix: the layout (bin/huecap, libexec/huecap/huecap-*,
// share/huecap/skeletons, include/huecap, lib/cmake/huecap), the installed huecap running from
// the prefix with its data found in share/huecap rather than the source tree, and a small C++
// project of a user's own built against the prefix with find_package(huecap). About 20 s (the
// consumer's configure and compile).
#include <fstream>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using huecap::test::CommandResult;
using huecap::test::run_command;
using huecap::test::shell_quote;

// One installed prefix per test process (CTest runs each test alone, maybe side by side).
const fs::path& installed_prefix() {
    static const fs::path prefix = [] {
        const fs::path p = huecap::test::scratch_dir(std::string("install_prefix_") +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
        const char* build = std::getenv("HUECAP_BUILD_DIR");
        const CommandResult r = run_command(shell_quote(HUECAP_CMAKE) + " --install " +
                                            shell_quote(build ? build : HUECAP_BUILD_TREE) + " --prefix " +
                                            shell_quote(p.string()));
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return p;
    }();
    return prefix;
}

CommandResult installed_huecap(const std::string& args) {
    // No HUECAP_SKELETONS: the installed programs must find their data themselves.
    return run_command("env -u HUECAP_SKELETONS " + shell_quote((installed_prefix() / "bin" / "huecap").string()) +
                       " " + args);
}

}  // namespace

TEST(Install, PutsProgramsDataHeadersAndThePackageInThePrefix) {
    const fs::path& p = installed_prefix();
    for (const char* rel : {"bin/huecap", "libexec/huecap/huecap-vision", "libexec/huecap/huecap-import",
                            "share/huecap/skeletons/paper15.json", "share/huecap/skeletons/marker_colours.json",
                            "share/huecap/skeletons/maps/mixamo.json", "include/huecap/clip.hpp",
                            "include/huecap/io/read.hpp", "lib/cmake/huecap/huecapConfig.cmake",
                            "lib/cmake/huecap/huecapConfigVersion.cmake", "lib/cmake/huecap/huecapTargets.cmake"})
        EXPECT_TRUE(fs::exists(p / rel)) << rel;
    EXPECT_FALSE(fs::exists(p / "bin" / "huecap-vision")) << "the programs behind the front belong in libexec";
}

TEST(Install, InstalledHuecapReadsTheDataOfItsPrefix) {
    const fs::path& p = installed_prefix();
    const fs::path dir = huecap::test::scratch_dir("install_run");
    const fs::path skeletons = p / "share" / "huecap" / "skeletons";
    // A template that exists only in the prefix: the solve can only find it there.
    fs::copy_file(skeletons / "paper15.skeleton.json", skeletons / "only_installed.skeleton.json",
                  fs::copy_options::overwrite_existing);
    const std::string walk = shell_quote((dir / "walk.csv").string());
    ASSERT_EQ(installed_huecap("convert builtin:walk " + walk).exit_code, 0);
    const CommandResult solved =
        installed_huecap("solve " + walk + " --skeleton only_installed -q -o " + shell_quote((dir / "walk.bvh").string()));
    EXPECT_EQ(solved.exit_code, 0) << solved.output;
    EXPECT_TRUE(fs::exists(dir / "walk.bvh"));
    // A missing template is looked for in the prefix, by the front and by a program behind it.
    ASSERT_EQ(installed_huecap("convert builtin:walk " + shell_quote((dir / "walk.glb").string())).exit_code, 0);
    for (const std::string& extra : std::vector<std::string>{"", " --onto " + shell_quote((dir / "walk.glb").string())}) {
        const CommandResult missing = installed_huecap("solve " + walk + " --skeleton no_such_template -o " +
                                                       shell_quote((dir / "x.bvh").string()) + extra);
        EXPECT_EQ(missing.exit_code, 1) << missing.output;
        EXPECT_NE(missing.output.find("in " + skeletons.string()), std::string::npos) << missing.output;
    }
    const CommandResult table = installed_huecap("rig table --paper");  // huecap-vision, from libexec
    EXPECT_EQ(table.exit_code, 0) << table.output;
}

TEST(Install, AUsersProjectBuildsAgainstThePrefixWithFindPackage) {
    const fs::path& p = installed_prefix();
    const fs::path src = huecap::test::scratch_dir("install_consumer");
    std::ofstream(src / "CMakeLists.txt") << "cmake_minimum_required(VERSION 3.16)\n"
                                             "project(consumer CXX)\n"
                                             "set(CMAKE_CXX_STANDARD 17)\n"
                                             "find_package(huecap 0.1 REQUIRED)\n"
                                             "add_executable(consumer main.cpp)\n"
                                             "target_link_libraries(consumer PRIVATE huecap::exporters huecap::io)\n";
    std::ofstream(src / "main.cpp") << "#include <cstdio>\n"
                                       "#include \"huecap/exporters/bvh_writer.hpp\"\n"
                                       "#include \"huecap/io/read.hpp\"\n"
                                       "int main(int, char** argv) {\n"
                                       "    const huecap::Clip clip = huecap::read_motion(\"builtin:walk\");\n"
                                       "    huecap::write_bvh(clip, argv[1]);\n"
                                       "    std::printf(\"%d joints, %d frames\\n\", clip.joint_count(), clip.frame_count());\n"
                                       "}\n";
    const fs::path build = src / "build";
    const CommandResult configure = run_command(shell_quote(HUECAP_CMAKE) + " -S " + shell_quote(src.string()) + " -B " +
                                                shell_quote(build.string()) + " -G Ninja -DCMAKE_BUILD_TYPE=Release" +
                                                " -DCMAKE_PREFIX_PATH=" + shell_quote(p.string()));
    ASSERT_EQ(configure.exit_code, 0) << configure.output;
    const CommandResult compile = run_command(shell_quote(HUECAP_CMAKE) + " --build " + shell_quote(build.string()));
    ASSERT_EQ(compile.exit_code, 0) << compile.output;
    const CommandResult ran = run_command(shell_quote((build / "consumer").string()) + " " +
                                          shell_quote((src / "walk.bvh").string()));
    ASSERT_EQ(ran.exit_code, 0) << ran.output;
    // The same take as the installed huecap reads it.
    const CommandResult info = installed_huecap("info " + shell_quote((src / "walk.bvh").string()) + " --json");
    ASSERT_EQ(info.exit_code, 0) << info.output;
    const std::size_t joints = info.output.find("\"joints\": ");
    const std::size_t frames = info.output.find("\"frames\": ");
    ASSERT_NE(joints, std::string::npos);
    ASSERT_NE(frames, std::string::npos);
    EXPECT_EQ(ran.output, std::to_string(std::stoi(info.output.substr(joints + 10))) + " joints, " +
                              std::to_string(std::stoi(info.output.substr(frames + 10))) + " frames\n");
}
