#pragma once
// Runs one shard of a manifest: each row as a child process of the huecap executable, up to
// `jobs` at once. A row whose record matches is skipped; a failing row is recorded with its
// error and the others go on. Each child's outputs are written atomically by the subcommand;
// the record is written after the child succeeded, so a killed shard leaves rows either done
// (output and record) or to be run again. The shard's summary, <manifest>.batch/
// summary-I-of-N.jsonl, is rewritten atomically whenever a row starts or ends.
//
// Why child processes and not threads: a crash or abort in one take cannot take the shard down,
// each take gets a fresh process (no state left by the previous one, memory returned), the
// subcommands' heavy libraries load only in the children that use them, and a row runs exactly
// the command a user would type. A process start costs milliseconds; a take costs seconds.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "huecap/batch/manifest.hpp"
#include "huecap/batch/shard.hpp"

namespace huecap {

struct BatchOptions {
    BatchShard shard;
    int jobs = 1;        // rows at once within the shard
    bool force = false;  // rerun rows whose record matches
    std::filesystem::path executable;  // the huecap that runs each row
    // Its version as `--version` prints it, recorded with each row; empty: ask the executable.
    std::string version;
    // Progress lines (rows done of rows, the current take); null for silence.
    std::function<void(const std::string&)> progress;
};

enum class BatchRowStatus { pending, running, done, skipped, failed };
const char* to_string(BatchRowStatus status);

struct BatchRowResult {
    int row = 0;
    BatchRowStatus status = BatchRowStatus::pending;
    double seconds = 0;
    std::vector<std::string> outputs;  // absolute paths of what the row wrote
    std::string error;                 // for failed rows: the child's error message
};

struct BatchReport {
    std::vector<BatchRowResult> rows;  // this shard's rows, in manifest order
    std::filesystem::path summary;     // the JSON Lines file written
    int count(BatchRowStatus status) const;
};

// Throws Error before running anything when the executable cannot tell its version or the
// state folder cannot be created; row failures are in the report, never thrown.
BatchReport run_batch(const BatchManifest& manifest, const BatchOptions& options);

// The summary file of one shard.
std::filesystem::path batch_summary_path(const BatchManifest& manifest, const BatchShard& shard);

}  // namespace huecap
