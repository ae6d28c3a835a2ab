#include "huecap/batch/batch_status.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "child_process.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/batch/row_record.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

struct SummaryEntry {
    std::string status, error;
};

// The latest word of any shard summary on each output: summaries are read oldest first, so a
// later run (another sharding, a rerun) overrides an earlier one.
std::map<std::string, SummaryEntry> latest_summary_entries(const BatchManifest& manifest) {
    std::vector<std::pair<fs::file_time_type, fs::path>> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(batch_state_dir(manifest), ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("summary-", 0) == 0 && e.path().extension() == ".jsonl")
            files.emplace_back(fs::last_write_time(e.path(), ec), e.path());
    }
    std::sort(files.begin(), files.end());
    std::map<std::string, SummaryEntry> latest;
    for (const auto& [time, file] : files) {
        std::string text;
        try {
            text = read_file(file);
        } catch (const Error&) {
            continue;
        }
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);) {
            try {
                const auto j = nlohmann::json::parse(line);
                const std::string status = j.at("status");
                if (status == "pending") continue;  // says nothing about the row's outcome
                latest[j.at("output")] = {status, j.value("error", "")};
            } catch (const std::exception&) {
                // a line cut by a full disk: the rest still counts
            }
        }
    }
    return latest;
}

}  // namespace

BatchStatus batch_status(const BatchManifest& manifest, const std::string& version) {
    BatchStatus status;
    const auto latest = latest_summary_entries(manifest);
    for (const BatchRow& row : manifest.rows) {
        BatchRowState s{row.index, "pending", {}};
        const auto found = read_row_record(batch_record_path(manifest, row));
        if (found && record_matches(*found, expected_record(manifest, row, version))) {
            s.state = "done";
        } else if (const auto it = latest.find(row.output_key()); it != latest.end()) {
            if (it->second.status == "failed") {
                s.state = "failed";
                s.error = it->second.error;
            } else if (it->second.status == "running") {
                s.state = "running";
            }
        }
        if (s.state == "done") ++status.done;
        else if (s.state == "failed") ++status.failed;
        else ++status.pending;
        status.rows.push_back(std::move(s));
    }
    return status;
}

std::string huecap_version_text() { return "huecap " HUECAP_VERSION; }

std::string executable_version(const fs::path& executable) {
    return batch_detail::run_capturing_stdout(executable, {"--version"});
}

}  // namespace huecap
