#include "huecap/batch/batch_run.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <cstdio>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "child_process.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/batch/batch_status.hpp"
#include "huecap/batch/row_record.hpp"
#include "huecap/error.hpp"
#include "row_log.hpp"

namespace huecap {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

void make_folder(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create " + dir.string() + ": " + ec.message());
}

// Temporary files a killed run of the row left behind (AtomicFile names them OUTPUT.tmp-PID-N).
void remove_stale_temporaries(const fs::path& output) {
    std::error_code ec;
    const std::string prefix = output.filename().string() + ".tmp-";
    for (const auto& e : fs::directory_iterator(output.parent_path(), ec))
        if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove(e.path(), ec);
}

class ShardRun {
public:
    ShardRun(const BatchManifest& manifest, const BatchOptions& options)
        : manifest_(manifest), options_(options), summary_(batch_summary_path(manifest, options.shard)) {
        if (options.jobs < 1) throw Error("--jobs " + std::to_string(options.jobs) + ": expected at least 1");
        version_ = options.version.empty() ? executable_version(options.executable) : options.version;
        make_folder(batch_state_dir(manifest) / "records");
        make_folder(batch_state_dir(manifest) / "logs");
        for (const BatchRow& row : manifest.rows)
            if (options.shard.contains(row.index)) {
                rows_.push_back(&row);
                report_.rows.push_back({row.index, BatchRowStatus::pending, 0, {}, {}});
            }
        report_.summary = summary_;
    }

    BatchReport run() {
        write_summary();
        std::deque<std::size_t> queue;
        std::vector<BatchRowRecord> expected(rows_.size());
        for (std::size_t i = 0; i < rows_.size(); ++i) {
            expected[i] = expected_record(manifest_, *rows_[i], version_);
            const auto found = read_row_record(batch_record_path(manifest_, *rows_[i]));
            if (!options_.force && found && record_matches(*found, expected[i])) {
                BatchRowResult& r = report_.rows[i];
                r.status = BatchRowStatus::skipped;
                r.seconds = found->seconds;
                for (const auto& o : found->outputs) r.outputs.push_back(o.first);
                ++finished_;
            } else {
                queue.push_back(i);
            }
        }
        if (finished_ > 0) say(std::to_string(finished_) + " of " + std::to_string(rows_.size()) + " rows already done, skipped");
        if (finished_ > 0) write_summary();

        std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
        while (!queue.empty() || !running.empty()) {
            while (!queue.empty() && static_cast<int>(running.size()) < options_.jobs) {
                const std::size_t i = queue.front();
                queue.pop_front();
                if (const auto pid = start(i)) running[*pid] = {i, Clock::now()};
            }
            if (running.empty()) continue;
            int status = 0;
            const pid_t pid = batch_detail::wait_any_child(status);
            if (pid < 0) throw Error("lost track of the batch's child processes");
            const auto it = running.find(pid);
            if (it == running.end()) continue;  // not a row (cannot happen in huecap batch)
            const auto [i, started] = it->second;
            running.erase(it);
            finish(i, status, std::chrono::duration<double>(Clock::now() - started).count(), expected[i]);
        }
        return report_;
    }

private:
    std::string progress_prefix() const {
        return "batch " + options_.shard.label() + ": " + std::to_string(finished_) + "/" + std::to_string(rows_.size()) + " rows";
    }
    void say(const std::string& text) const {
        if (options_.progress) options_.progress(progress_prefix() + ", " + text);
    }
    static std::string describe(const BatchRow& row) {
        return "row " + std::to_string(row.index) + " (" + row.command + " " + row.input + " -> " + row.output + ")";
    }

    // Starts row i's child; a row that cannot start fails at once (nullopt).
    std::optional<pid_t> start(std::size_t i) {
        const BatchRow& row = *rows_[i];
        BatchRowResult& r = report_.rows[i];
        std::error_code ec;
        fs::remove(batch_record_path(manifest_, row), ec);  // not done until this run says so
        try {
            for (const fs::path& out : row.outputs) {
                make_folder(out.parent_path());
                remove_stale_temporaries(out);
            }
            const pid_t pid = batch_detail::start_child(options_.executable, batch_row_command(row), manifest_.folder,
                                                        batch_log_path(manifest_, row));
            r.status = BatchRowStatus::running;
            say("running " + describe(row));
            write_summary();
            return pid;
        } catch (const Error& e) {
            fail(i, e.what());
            return std::nullopt;
        }
    }

    void finish(std::size_t i, int status, double seconds, BatchRowRecord record) {
        const BatchRow& row = *rows_[i];
        BatchRowResult& r = report_.rows[i];
        r.seconds = seconds;
        if (!batch_detail::exited_cleanly(status)) {
            fail(i, batch_detail::row_error_message(batch_log_path(manifest_, row), batch_detail::describe_exit(status)));
            return;
        }
        record.seconds = seconds;
        for (const fs::path& out : row.outputs) {
            std::error_code ec;
            const auto bytes = fs::file_size(out, ec);
            if (ec) {
                fail(i, "huecap " + row.command + " succeeded but did not write " + out.string());
                return;
            }
            record.outputs.emplace_back(out.string(), bytes);
            r.outputs.push_back(out.string());
        }
        try {
            write_row_record(batch_record_path(manifest_, row), record);
        } catch (const Error& e) {
            fail(i, e.what());
            return;
        }
        r.status = BatchRowStatus::done;
        ++finished_;
        char took[32];
        std::snprintf(took, sizeof took, "%.2f s", seconds);
        say(describe(row) + " done in " + took);
        write_summary();
    }

    // A failed row leaves no output: what is there was made for other inputs or arguments, or
    // half by a crashed run, and must not pass for this row's result.
    void fail(std::size_t i, const std::string& error) {
        const BatchRow& row = *rows_[i];
        BatchRowResult& r = report_.rows[i];
        for (const fs::path& out : row.outputs) {
            std::error_code ec;
            fs::remove(out, ec);
            remove_stale_temporaries(out);
        }
        r.status = BatchRowStatus::failed;
        r.error = error;
        r.outputs.clear();
        ++finished_;
        say(describe(row) + " FAILED: " + error);
        write_summary();
    }

    void write_summary() {
        std::string text;
        for (std::size_t i = 0; i < rows_.size(); ++i) {
            const BatchRow& row = *rows_[i];
            const BatchRowResult& r = report_.rows[i];
            nlohmann::json j{{"row", r.row},
                             {"line", row.line},
                             {"command", row.command},
                             {"input", row.input},
                             {"output", row.output},
                             {"status", to_string(r.status)},
                             {"seconds", r.seconds},
                             {"outputs", r.outputs},
                             {"error", r.error}};
            text += j.dump() + "\n";
        }
        write_file_atomically(summary_, text);
    }

    const BatchManifest& manifest_;
    const BatchOptions& options_;
    fs::path summary_;
    std::string version_;
    std::vector<const BatchRow*> rows_;
    BatchReport report_;
    std::size_t finished_ = 0;
};

}  // namespace

const char* to_string(BatchRowStatus status) {
    switch (status) {
        case BatchRowStatus::pending: return "pending";
        case BatchRowStatus::running: return "running";
        case BatchRowStatus::done: return "done";
        case BatchRowStatus::skipped: return "skipped";
        case BatchRowStatus::failed: return "failed";
    }
    return "pending";
}

int BatchReport::count(BatchRowStatus status) const {
    return static_cast<int>(std::count_if(rows.begin(), rows.end(), [&](const BatchRowResult& r) { return r.status == status; }));
}

fs::path batch_summary_path(const BatchManifest& manifest, const BatchShard& shard) {
    return batch_state_dir(manifest) /
           ("summary-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".jsonl");
}

BatchReport run_batch(const BatchManifest& manifest, const BatchOptions& options) {
    return ShardRun(manifest, options).run();
}

}  // namespace huecap
