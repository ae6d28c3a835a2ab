#pragma once
// Which rows of a manifest one process runs: shard I of N runs rows k with k mod N == I.
#include <functional>
#include <optional>
#include <string>

namespace huecap {

struct BatchShard {
    int index = 0;
    int count = 1;
    bool contains(int row) const { return row % count == index; }
    std::string label() const;  // "1/3"
};

// Reads an environment variable; empty optional when unset. Tests pass their own.
using EnvironmentLookup = std::function<std::optional<std::string>(const std::string&)>;
EnvironmentLookup process_environment();

// "I/N" with 0 <= I < N, or "auto": SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) of
// SLURM_ARRAY_TASK_COUNT for a Slurm job array, else JOB_COMPLETION_INDEX of HUECAP_SHARDS for a
// Kubernetes Indexed Job. Throws Error saying what to set when neither is there.
BatchShard parse_batch_shard(const std::string& text, const EnvironmentLookup& env = process_environment());

}  // namespace huecap
