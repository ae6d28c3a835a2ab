#pragma once
// Shared by the tests: where the real recordings are, how to run the huecap executable and the
// validation scripts.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace huecap::test {

// ../shared/data next to the source tree, or $HUECAP_DATA; nullopt when neither exists.
std::optional<std::filesystem::path> shared_data_dir();
std::filesystem::path scripts_dir();
// tests/data: small inputs committed with the tests (footage/ holds rendered takes).
std::filesystem::path test_data_dir();
std::filesystem::path huecap_exe();
// A fresh, empty folder for one test's outputs (under the build tree's Testing/ folder).
std::filesystem::path scratch_dir(const std::string& name);

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing what it prints.
CommandResult run_command(const std::string& command_line);
// Quotes one argument for the shell.
std::string shell_quote(const std::string& arg);
// The shell command line running the built huecap with `args`, each quoted.
std::string huecap_command_line(const std::vector<std::string>& args);

}  // namespace huecap::test

// Skips the current test with a visible message unless the shared data folder holds `rel`;
// otherwise defines `data_path` as the full path.
#define HUECAP_REQUIRE_DATA(data_path, rel)                                                   \
    const auto huecap_data_dir_ = ::huecap::test::shared_data_dir();                          \
    if (!huecap_data_dir_ || !std::filesystem::exists(*huecap_data_dir_ / (rel)))             \
        GTEST_SKIP() << "shared data not found (" << (rel)                                    \
                     << "): set HUECAP_DATA to the folder holding ../shared/data";            \
    const std::filesystem::path data_path = *huecap_data_dir_ / (rel)
