#pragma once
// Starting huecap child processes for batch rows, and reading how they ended.
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace huecap::batch_detail {

// Starts `executable args...` in `cwd` with stdin from /dev/null and stdout and stderr into
// `log` (truncated). The child gets SIGTERM if the batch process dies, so a killed shard leaves
// no orphans writing files. Throws Error when it cannot start.
pid_t start_child(const std::filesystem::path& executable, const std::vector<std::string>& args,
                  const std::filesystem::path& cwd, const std::filesystem::path& log);

// Waits for any child; returns its pid and fills the wait status. -1 when there is none.
pid_t wait_any_child(int& status);

// "exited with status 3", "killed by signal 11 (Segmentation fault)"; empty for exit 0.
std::string describe_exit(int status);
bool exited_cleanly(int status);

// Runs `executable args...` and returns what it printed on stdout (trailing whitespace cut).
// Throws Error when it cannot run or does not exit 0.
std::string run_capturing_stdout(const std::filesystem::path& executable, const std::vector<std::string>& args);

}  // namespace huecap::batch_detail
