#pragma once
// Where the running huecap sits, and so where its parts are. An installed huecap is
//   <prefix>/bin/huecap                 the front: light subcommands, hands the rest on
//   <prefix>/libexec/huecap/huecap-*    the programs that carry the heavy libraries
//   <prefix>/share/huecap/skeletons     the shipped data (huecap::skeletons_dir())
// A build tree has all programs side by side in one folder and no prefix.
#include <filesystem>

namespace huecap {

// The running executable's path (/proc/self/exe), empty when it cannot be read.
std::filesystem::path running_executable();

// The prefix of an installed huecap: the folder above the running executable's bin/ or
// libexec/huecap/; empty for a build tree.
std::filesystem::path install_prefix();

// A huecap program by its file name ("huecap-vision"): beside the running executable, else in
// <prefix>/libexec/huecap. Empty when neither holds an executable file of that name.
std::filesystem::path find_huecap_program(const std::string& name);

}  // namespace huecap
