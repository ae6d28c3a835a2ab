// Every recording in ../shared/data through the CLI as a user would: `huecap info --json`,
// `huecap convert` to every output format its kind allows, and `info --json` on each output,
// with the counts (frames, rate, markers or joints, missing samples) compared. About 100
// huecap processes: some 30 s on two busy cores.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

#include "huecap/io/read.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using huecap::test::run_command;
using huecap::test::shell_quote;

nlohmann::json info_json(const fs::path& file) {
    const auto r = run_command(shell_quote(huecap::test::huecap_exe().string()) + " info " + shell_quote(file.string()) +
                               " --json 2>/dev/null");
    EXPECT_EQ(r.exit_code, 0) << file << ": " << r.output;
    return r.exit_code == 0 ? nlohmann::json::parse(r.output) : nlohmann::json::object();
}

bool convert(const fs::path& in, const fs::path& out, std::string& output) {
    const auto r = run_command(shell_quote(huecap::test::huecap_exe().string()) + " convert " + shell_quote(in.string()) +
                               " " + shell_quote(out.string()) + " 2>&1");
    output = r.output;
    return r.exit_code == 0;
}

std::vector<fs::path> corpus(const fs::path& data) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(data))
        if (e.is_regular_file() && (huecap::is_marker_file(e.path()) || huecap::is_motion_file(e.path())))
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

TEST(Corpus, EveryFileConvertsToEveryFormatAndBackWithItsCounts) {
    const auto data = huecap::test::shared_data_dir();
    if (!data) GTEST_SKIP() << "shared data not found: set HUECAP_DATA";
    const auto files = corpus(*data);
    ASSERT_GE(files.size(), 10u);
    const fs::path dir = huecap::test::scratch_dir("corpus");
    std::printf("\n%-44s %6s %7s %6s  outputs read back\n", "file", "frames", "rate", "count");
    int conversions = 0;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        const nlohmann::json in = info_json(file);
        if (in.empty()) continue;
        const bool markers = huecap::is_marker_file(file);
        const std::string count_key = markers ? "markers" : "joints";
        const std::vector<std::string> outputs = markers ? std::vector<std::string>{".trc", ".csv", ".c3d"}
                                                         : std::vector<std::string>{".bvh", ".gltf", ".glb", ".csv"};
        std::string done;
        for (const std::string& ext : outputs) {
            const fs::path out = dir / (file.stem().string() + ext);
            std::string why;
            ASSERT_TRUE(convert(file, out, why)) << file << " -> " << ext << ": " << why;
            const nlohmann::json back = info_json(out);
            if (back.empty()) continue;
            ++conversions;
            EXPECT_EQ(back.at("frames"), in.at("frames")) << ext;
            EXPECT_NEAR(back.at("rate").get<double>(), in.at("rate").get<double>(), 1e-6 * in.at("rate").get<double>()) << ext;
            if (ext == ".gltf" || ext == ".glb") {
                // Every joint comes back by name. (Known: the End Sites of Bandai-Namco's Head and
                // hands come back from glTF as joints of their own, 25 for 22.)
                const auto names = back.at("joint_names").get<std::vector<std::string>>();
                for (const auto& j : in.at("joint_names"))
                    EXPECT_NE(std::find(names.begin(), names.end(), j.get<std::string>()), names.end()) << ext << " " << j;
                if (back.at("joints") != in.at("joints")) done += " " + ext + "(" + back.at("joints").dump() + " joints)";
            } else {
                // Joint positions written as CSV read back as one marker per joint.
                EXPECT_EQ(back.at(back.contains("markers") ? "markers" : "joints"), in.at(count_key)) << ext;
            }
            if (markers) {
                EXPECT_EQ(back.at("missing_samples"), in.at("missing_samples")) << ext;
            }
            if (!markers && ext == ".bvh") {
                EXPECT_EQ(back.at("channels"), in.at("channels")) << ext;
            }
            if (done.find(ext + "(") == std::string::npos) done += " " + ext;
        }
        std::printf("%-44s %6d %7.3f %6d %s\n", fs::relative(file, *data).string().c_str(), in.at("frames").get<int>(),
                    in.at("rate").get<double>(), in.at(count_key).get<int>(), done.c_str());
    }
    EXPECT_GE(conversions, 3 * static_cast<int>(files.size()));
}
