// huecap batch MANIFEST.csv: a library of takes, one job a manifest row, sharded across
// processes or cluster tasks; huecap batch status MANIFEST.csv: what is done, failed, pending.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <unistd.h>

#include "commands.hpp"
#include "huecap/batch/batch_run.hpp"
#include "huecap/batch/batch_status.hpp"
#include "huecap/error.hpp"

namespace huecap::cli {

namespace fs = std::filesystem;

namespace {

struct BatchArgs {
    std::string manifest, shard = "0/1", status_manifest;
    int jobs = 1;
    bool force = false, quiet = false;
};

// The running huecap: every row runs as a child process of this same executable.
fs::path this_executable() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw Error("cannot find the running huecap executable (/proc/self/exe): " + ec.message());
    return exe;
}

void run_shard(const BatchArgs& a) {
    const BatchManifest manifest = read_batch_manifest(a.manifest);
    BatchOptions options;
    options.shard = parse_batch_shard(a.shard);
    options.jobs = a.jobs;
    options.force = a.force;
    options.executable = this_executable();
    options.version = huecap_version_text();
    if (!a.quiet) options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const BatchReport report = run_batch(manifest, options);
    const int failed = report.count(BatchRowStatus::failed);
    std::printf("batch %s: %zu rows: %d done, %d skipped (already done), %d failed; summary %s\n",
                options.shard.label().c_str(), report.rows.size(), report.count(BatchRowStatus::done),
                report.count(BatchRowStatus::skipped), failed, report.summary.c_str());
    for (const BatchRowResult& r : report.rows)
        if (r.status == BatchRowStatus::failed)
            std::printf("  row %d (line %d) failed: %s\n", r.row, manifest.rows[static_cast<std::size_t>(r.row)].line,
                        r.error.c_str());
    std::fflush(stdout);
    if (failed > 0) throw Error(std::to_string(failed) + " of " + std::to_string(report.rows.size()) + " rows failed");
}

void show_status(const BatchArgs& a) {
    const BatchManifest manifest = read_batch_manifest(a.status_manifest);
    const BatchStatus status = batch_status(manifest, huecap_version_text());
    for (const BatchRowState& s : status.rows) {
        const BatchRow& row = manifest.rows[static_cast<std::size_t>(s.row)];
        std::printf("%5d  %-8s %s %s -> %s%s%s\n", s.row, s.state.c_str(), row.command.c_str(), row.input.c_str(),
                    row.output.c_str(), s.error.empty() ? "" : ": ", s.error.c_str());
    }
    std::printf("%zu rows: %d done, %d failed, %d pending\n", status.rows.size(), status.done, status.failed, status.pending);
}

}  // namespace

void add_batch_command(CLI::App& app) {
    auto a = std::make_shared<BatchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "batch",
        "Run a manifest of takes: a CSV with the header command,input,output,args, one job a row\n"
        "(command: convert, solve, capture or render; args: the rest of its command line; paths\n"
        "relative to the manifest). Each row runs as its own huecap process. A row whose output\n"
        "exists and whose record (input content, args, huecap version) matches is skipped, so a\n"
        "rerun finishes only what is missing. Records, logs and one JSON Lines summary per shard go\n"
        "to MANIFEST.batch/ beside the manifest. Exit status 1 when any row failed.\n"
        "Example: huecap batch takes.csv --shard auto --jobs 2     (one task of a Slurm job array)");
    cmd->add_option("MANIFEST", a->manifest, "Manifest CSV");
    cmd->add_option("--shard", a->shard,
                    "I/N: run rows k with k mod N == I; auto: from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT\n"
                    "or JOB_COMPLETION_INDEX/HUECAP_SHARDS")
        ->capture_default_str();
    cmd->add_option("-j,--jobs", a->jobs, "Rows run at once in this shard")->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_flag("--force", a->force, "Run every row again, even those already done");
    cmd->add_flag("-q,--quiet", a->quiet, "No progress lines");
    CLI::App* status = cmd->add_subcommand("status", "Every row of a manifest: done, failed (with its error) or pending");
    status->add_option("MANIFEST", a->status_manifest, "Manifest CSV")->required();
    status->callback([a] { show_status(*a); });
    cmd->callback([a, status] {
        if (status->parsed()) return;
        if (a->manifest.empty()) throw Error("batch: give the manifest CSV (or `huecap batch status MANIFEST.csv`)");
        run_shard(*a);
    });
}

}  // namespace huecap::cli
