#include "huecap/batch/shard.hpp"

#include <charconv>
#include <cstdlib>

#include "huecap/error.hpp"

namespace huecap {

namespace {

std::optional<int> parse_int(const std::string& text) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [p, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || p != end) return std::nullopt;
    return value;
}

BatchShard checked(int index, int count, const std::string& what) {
    if (count < 1 || index < 0 || index >= count)
        throw Error(what + ": shard " + std::to_string(index) + " of " + std::to_string(count) +
                    " does not exist (expected 0 <= I < N)");
    return {index, count};
}

int env_int(const EnvironmentLookup& env, const std::string& name) {
    const auto text = env(name);
    const auto value = text ? parse_int(*text) : std::nullopt;
    if (!value) throw Error("--shard auto: " + name + " is '" + text.value_or("") + "', not a whole number");
    return *value;
}

}  // namespace

std::string BatchShard::label() const { return std::to_string(index) + "/" + std::to_string(count); }

EnvironmentLookup process_environment() {
    return [](const std::string& name) -> std::optional<std::string> {
        const char* v = std::getenv(name.c_str());
        if (!v) return std::nullopt;
        return std::string(v);
    };
}

BatchShard parse_batch_shard(const std::string& text, const EnvironmentLookup& env) {
    if (text == "auto") {
        if (env("SLURM_ARRAY_TASK_ID")) {
            if (!env("SLURM_ARRAY_TASK_COUNT"))
                throw Error("--shard auto: SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
            // --array=1-3 numbers tasks from 1: shards count from the array's first task.
            const int first = env("SLURM_ARRAY_TASK_MIN") ? env_int(env, "SLURM_ARRAY_TASK_MIN") : 0;
            return checked(env_int(env, "SLURM_ARRAY_TASK_ID") - first, env_int(env, "SLURM_ARRAY_TASK_COUNT"),
                           "--shard auto (Slurm array task)");
        }
        if (env("JOB_COMPLETION_INDEX")) {
            if (!env("HUECAP_SHARDS"))
                throw Error("--shard auto: JOB_COMPLETION_INDEX is set but HUECAP_SHARDS is not: set it to the "
                            "Indexed Job's completions");
            return checked(env_int(env, "JOB_COMPLETION_INDEX"), env_int(env, "HUECAP_SHARDS"),
                           "--shard auto (Kubernetes Indexed Job)");
        }
        throw Error("--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX (a "
                    "Kubernetes Indexed Job) is set; give --shard I/N");
    }
    const auto slash = text.find('/');
    const auto index = slash == std::string::npos ? std::nullopt : parse_int(text.substr(0, slash));
    const auto count = slash == std::string::npos ? std::nullopt : parse_int(text.substr(slash + 1));
    if (!index || !count) throw Error("--shard '" + text + "': expected I/N (for example 0/3) or auto");
    return checked(*index, *count, "--shard " + text);
}

}  // namespace huecap
