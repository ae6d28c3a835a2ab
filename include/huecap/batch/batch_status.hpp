#pragma once
// `huecap batch status`: every row of a manifest as done (its record matches and its outputs
// are there), failed (the latest shard summary that ran it says so) or pending, read from the
// records and all shard summaries, whatever sharding wrote them.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/batch/manifest.hpp"

namespace huecap {

struct BatchRowState {
    int row = 0;
    std::string state;  // "done", "failed", "running" or "pending"
    std::string error;  // for failed rows
};

struct BatchStatus {
    std::vector<BatchRowState> rows;
    int done = 0, failed = 0, pending = 0;  // running rows count as pending
};

// `version` is the running huecap's version: a record made by another version is not done.
BatchStatus batch_status(const BatchManifest& manifest, const std::string& version);

// `EXE --version` as the executable prints it. Throws Error when it cannot be run.
std::string executable_version(const std::filesystem::path& executable);
// This build's version as `huecap --version` prints it ("huecap 0.1.0"), from the project's
// version in CMakeLists.txt: what the CLI records without starting a process to ask.
std::string huecap_version_text();

}  // namespace huecap
