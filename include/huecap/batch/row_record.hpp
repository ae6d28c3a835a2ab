#pragma once
// What a finished row leaves beside the manifest (<manifest>.batch/records/): the command, its
// input's content hash, its arguments, huecap's version and the outputs' sizes. A row is done
// when its record matches the manifest row as it is now and every output is still there.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "huecap/batch/manifest.hpp"

namespace huecap {

struct BatchRowRecord {
    std::string command, input, output, args;
    std::string input_hash;
    std::string version;  // `huecap --version` of the executable that ran the row
    std::vector<std::pair<std::string, std::uintmax_t>> outputs;  // absolute path, size in bytes
    double seconds = 0;
};

// The folder holding a manifest's records, logs and shard summaries: takes.csv -> takes.batch/.
std::filesystem::path batch_state_dir(const BatchManifest& manifest);
// Where one row's record lives (named by its output, so it does not depend on the sharding).
std::filesystem::path batch_record_path(const BatchManifest& manifest, const BatchRow& row);
// Where one row's child process output (stdout and stderr) goes.
std::filesystem::path batch_log_path(const BatchManifest& manifest, const BatchRow& row);

// The record as it should be for `row` now (outputs empty: the caller measures them).
BatchRowRecord expected_record(const BatchManifest& manifest, const BatchRow& row, const std::string& version);
// Reads a record; nullopt when missing or unreadable (treated as not done).
std::optional<BatchRowRecord> read_row_record(const std::filesystem::path& file);
void write_row_record(const std::filesystem::path& file, const BatchRowRecord& record);  // atomically
// Whether `found` records the same work as `expected` and its outputs still have their sizes.
bool record_matches(const BatchRowRecord& found, const BatchRowRecord& expected);

}  // namespace huecap
