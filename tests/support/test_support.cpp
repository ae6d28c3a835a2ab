#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

#include <gtest/gtest.h>

namespace huecap::test {

namespace fs = std::filesystem;

std::optional<fs::path> shared_data_dir() {
    if (const char* env = std::getenv("HUECAP_DATA"); env && *env && fs::is_directory(env))
        return fs::path(env);
    if (fs::is_directory(HUECAP_DEFAULT_DATA)) return fs::path(HUECAP_DEFAULT_DATA);
    return std::nullopt;
}

fs::path scripts_dir() { return HUECAP_SCRIPTS_DIR; }

fs::path test_data_dir() { return HUECAP_TEST_DATA_DIR; }

fs::path huecap_exe() { return HUECAP_EXE; }

std::string huecap_command_line(const std::vector<std::string>& args) {
    std::string line = shell_quote(huecap_exe().string());
    for (const std::string& a : args) line += " " + shell_quote(a);
    return line;
}

fs::path scratch_dir(const std::string& name) {
    const char* build = std::getenv("HUECAP_BUILD_DIR");
    // Named after the running test too: CTest runs tests side by side, each in its own process,
    // and two tests asking for the same name must not wipe each other's files.
    std::string folder = name;
    if (const auto* test = ::testing::UnitTest::GetInstance()->current_test_info()) {
        std::string id = std::string(test->test_suite_name()) + "." + test->name();
        for (char& c : id)
            if (c == '/') c = '_';
        folder += "@" + id;
    }
    fs::path dir = fs::path(build && *build ? build : fs::temp_directory_path().string()) /
                   "Testing" / "scratch" / folder;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string shell_quote(const std::string& arg) {
    std::string out = "'";
    for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

CommandResult run_command(const std::string& command_line) {
    CommandResult result;
    FILE* pipe = ::popen((command_line + " 2>&1").c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer{};
    size_t n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

}  // namespace huecap::test
