// `huecap batch` on a manifest of real recordings (C3D, TRC and BVH from ../shared/data, and a
// small capture filmed by `huecap synth`): one shard, two and three shards in parallel
// processes write byte-identical outputs; a rerun skips every row in under a second; an edited
// row alone runs again; a broken input fails alone and leaves no output; a killed shard, run
// again, completes only what was missing.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "huecap/atomic_file.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string q(const fs::path& p) { return test::shell_quote(p.string()); }

std::string batch_command(const fs::path& manifest, const std::string& args) {
    return q(test::huecap_exe()) + " batch " + q(manifest) + " " + args;
}

// Runs several commands at once (parallel shards); their exit codes and outputs.
std::vector<test::CommandResult> run_parallel(const std::vector<std::string>& commands) {
    std::vector<test::CommandResult> results(commands.size());
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < commands.size(); ++i)
        threads.emplace_back([&, i] { results[i] = test::run_command(commands[i]); });
    for (auto& t : threads) t.join();
    return results;
}

// Every file under `dir` except the batch's own state folder, by relative path.
std::map<std::string, std::string> outputs_under(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir / "out"))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
    return files;
}

std::vector<nlohmann::json> read_jsonl(const fs::path& file) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(read_file(file));
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
}

int count_status(const std::vector<nlohmann::json>& summary, const std::string& status) {
    int n = 0;
    for (const auto& j : summary) n += j["status"] == status ? 1 : 0;
    return n;
}

// Processor time (user + system) of this process's finished children so far.
double child_cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_CHILDREN, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// A small synthetic take (`huecap synth`, 1 s of the built-in walk), filmed once per run.
const fs::path& synth_take() {
    static const fs::path take = [] {
        const fs::path dir = test::scratch_dir("batch_synth_take");
        const auto r = test::run_command(q(test::huecap_exe()) + " synth builtin:walk --seconds 1 -o " + q(dir));
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return dir;
    }();
    return take;
}

// The manifest of real files: inputs by absolute path, outputs relative to the manifest.
std::string real_manifest(const fs::path& data) {
    std::string m = "command,input,output,args\n";
    m += "convert," + (data / "c3d/cmu_85_02.c3d").string() + ",out/cmu_85_02.trc,\n";
    m += "convert," + (data / "c3d/c3d.org_sample01/Eb015pi.c3d").string() + ",out/Eb015pi.csv,\n";
    m += "convert," + (data / "bvh/cmu_131_01.bvh").string() + ",out/cmu_131_01.glb,--input-units cmu --mesh box\n";
    m += "convert," + (data / "bvh/bandai_dataset-1_bow_normal_001.bvh").string() + ",out/bow.bvh,--units cm\n";
    m += "solve," + (data / "trc/motek_T_pose_cmu41.trc").string() +
         ",out/motek.bvh,\"--markerset cmu41 --angles out/motek_angles.csv\"\n";
    m += "solve," + (data / "c3d/cmu_85_02.c3d").string() + ",out/cmu_85_02.glb,--markerset cmu41 --threads 1\n";
    m += "capture," + synth_take().string() + ",out/walk.trc,--markerset paper15\n";
    return m;
}

fs::path write_manifest_in(const std::string& name, const std::string& text) {
    const fs::path dir = test::scratch_dir(name);
    write_file_atomically(dir / "takes.csv", text);
    return dir / "takes.csv";
}

}  // namespace

TEST(BatchRun, ShardsWriteTheSameBytesAndRerunsSkip) {
    HUECAP_REQUIRE_DATA(cmu_85_02, "c3d/cmu_85_02.c3d");
    const fs::path data = cmu_85_02.parent_path().parent_path();
    const std::string manifest = real_manifest(data);
    const int rows = 7;

    const fs::path one = write_manifest_in("batch_one_shard", manifest);
    const auto r1 = test::run_command(batch_command(one, "--shard 0/1 --jobs 2"));
    ASSERT_EQ(r1.exit_code, 0) << r1.output;
    const auto reference = outputs_under(one.parent_path());
    ASSERT_EQ(reference.size(), 8u) << r1.output;  // seven rows, one with bend angles besides
    const auto summary = read_jsonl(one.parent_path() / "takes.batch/summary-0-of-1.jsonl");
    ASSERT_EQ(summary.size(), static_cast<std::size_t>(rows));
    EXPECT_EQ(count_status(summary, "done"), rows);
    for (const auto& j : summary) EXPECT_GT(j["seconds"].get<double>(), 0.0) << j;

    for (int shards : {2, 3}) {
        SCOPED_TRACE(std::to_string(shards) + " shards");
        const fs::path file = write_manifest_in("batch_" + std::to_string(shards) + "_shards", manifest);
        std::vector<std::string> commands;
        for (int i = 0; i < shards; ++i) commands.push_back(batch_command(file, "--shard " + std::to_string(i) + "/" + std::to_string(shards)));
        const auto results = run_parallel(commands);
        int run = 0;
        for (int i = 0; i < shards; ++i) {
            EXPECT_EQ(results[i].exit_code, 0) << results[i].output;
            const auto s = read_jsonl(file.parent_path() / ("takes.batch/summary-" + std::to_string(i) + "-of-" + std::to_string(shards) + ".jsonl"));
            for (const auto& j : s) EXPECT_EQ(j["row"].get<int>() % shards, i) << j;
            run += static_cast<int>(s.size());
        }
        EXPECT_EQ(run, rows);
        const auto got = outputs_under(file.parent_path());
        ASSERT_EQ(got.size(), reference.size());
        for (const auto& [name, bytes] : reference) {
            ASSERT_TRUE(got.count(name)) << name;
            EXPECT_TRUE(got.at(name) == bytes) << name << " differs from the one-shard run";
        }
        const auto status = test::run_command(q(test::huecap_exe()) + " batch status " + q(file));
        EXPECT_EQ(status.exit_code, 0) << status.output;
        EXPECT_NE(status.output.find("7 rows: 7 done, 0 failed, 0 pending"), std::string::npos) << status.output;
    }

    // A rerun skips every row, fast: it starts no row's process, and costs under a second of
    // processor time (wall time, printed, depends on how busy the machine is).
    const auto start = Clock::now();
    const double cpu_before = child_cpu_seconds();
    const auto again = test::run_command(batch_command(one, "--shard 0/1"));
    const double cpu = child_cpu_seconds() - cpu_before;
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_EQ(again.exit_code, 0) << again.output;
    EXPECT_LT(cpu, 1.0) << again.output;
    EXPECT_EQ(again.output.find("running row"), std::string::npos) << again.output;
    EXPECT_EQ(count_status(read_jsonl(one.parent_path() / "takes.batch/summary-0-of-1.jsonl"), "skipped"), rows) << again.output;
    EXPECT_TRUE(outputs_under(one.parent_path()) == reference);
    std::printf("rerun of %d finished rows: %.3f s (%.3f s of processor time)\n", rows, seconds, cpu);

    // An edited row runs again, alone; --force runs them all.
    std::string edited = manifest;
    edited.replace(edited.find("--units cm"), 10, "--units mm");
    write_file_atomically(one, edited);
    const auto after_edit = test::run_command(batch_command(one, ""));
    EXPECT_EQ(after_edit.exit_code, 0) << after_edit.output;
    const auto s = read_jsonl(one.parent_path() / "takes.batch/summary-0-of-1.jsonl");
    EXPECT_EQ(count_status(s, "done"), 1);
    EXPECT_EQ(count_status(s, "skipped"), rows - 1);
    EXPECT_EQ(s[3]["status"], "done");
    EXPECT_FALSE(read_file(one.parent_path() / "out/bow.bvh") == reference.at("out/bow.bvh"));
}

TEST(BatchRun, ABrokenRowFailsAloneAndLeavesNoOutput) {
    HUECAP_REQUIRE_DATA(cmu_85_02, "c3d/cmu_85_02.c3d");
    const fs::path data = cmu_85_02.parent_path().parent_path();
    const fs::path dir = test::scratch_dir("batch_broken");
    // A C3D cut after its parameter section, and a BVH cut mid-hierarchy.
    const std::string c3d = read_file(data / "c3d/cmu_85_02.c3d");
    write_file_atomically(dir / "cut.c3d", c3d.substr(0, 3000));
    const std::string bvh = read_file(data / "bvh/cmu_131_01.bvh");
    write_file_atomically(dir / "cut.bvh", bvh.substr(0, 400));
    const std::string manifest = "command,input,output,args\n"
                                 "convert," + (data / "c3d/cmu_85_02.c3d").string() + ",out/good.trc,\n"
                                 "convert,cut.c3d,out/cut.trc,\n"
                                 "convert,cut.bvh,out/cut.glb,\n"
                                 "convert,missing.c3d,out/missing.trc,\n"
                                 "convert," + (data / "bvh/cmu_131_01.bvh").string() + ",out/good.bvh,\n";
    write_file_atomically(dir / "takes.csv", manifest);
    fs::create_directories(dir / "out");
    write_file_atomically(dir / "out/cut.trc", "an old output of another input");  // must not pass for this row's

    const auto r = test::run_command(batch_command(dir / "takes.csv", "--jobs 2"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("3 of 5 rows failed"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "out/good.trc"));
    EXPECT_TRUE(fs::exists(dir / "out/good.bvh"));
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir / "out")) left.push_back(e.path().filename().string());
    EXPECT_EQ(left.size(), 2u) << "only the good rows' outputs, no temporaries: " << testing::PrintToString(left);

    const auto summary = read_jsonl(dir / "takes.batch/summary-0-of-1.jsonl");
    ASSERT_EQ(summary.size(), 5u);
    for (int row : {1, 2, 3}) {
        EXPECT_EQ(summary[row]["status"], "failed") << summary[row];
        const std::string error = summary[row]["error"];
        EXPECT_FALSE(error.empty());
        EXPECT_NE(error.find(summary[row]["input"].get<std::string>()), std::string::npos)
            << "the error names the input: " << error;
        EXPECT_TRUE(summary[row]["outputs"].empty());
    }
    EXPECT_EQ(summary[0]["status"], "done");
    EXPECT_EQ(summary[4]["status"], "done");

    const auto status = test::run_command(q(test::huecap_exe()) + " batch status " + q(dir / "takes.csv"));
    EXPECT_NE(status.output.find("5 rows: 2 done, 3 failed, 0 pending"), std::string::npos) << status.output;
    EXPECT_NE(status.output.find("failed   convert cut.c3d -> out/cut.trc: "), std::string::npos) << status.output;
}

TEST(BatchRun, AKilledShardRerunCompletesOnlyWhatWasMissing) {
    HUECAP_REQUIRE_DATA(cmu_85_02, "c3d/cmu_85_02.c3d");
    const fs::path data = cmu_85_02.parent_path().parent_path();
    std::string manifest = "command,input,output,args\n";
    const int rows = 8;
    for (int k = 0; k < rows; ++k)
        manifest += "solve," + (data / "c3d/cmu_85_02.c3d").string() + ",out/take" + std::to_string(k) +
                    ".bvh,--markerset cmu41 --threads 1" + (k % 2 ? " --lowpass 6" : "") + "\n";
    const fs::path file = write_manifest_in("batch_killed", manifest);
    const fs::path records = file.parent_path() / "takes.batch/records";

    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string exe = test::huecap_exe().string(), path = file.string();
        ::execl(exe.c_str(), exe.c_str(), "batch", path.c_str(), "--quiet", static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // Kill the shard once some rows, not all, are done.
    int done = 0;
    for (int wait = 0; wait < 3000 && done < 3; ++wait) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        done = 0;
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(records, ec)) done += e.path().extension() == ".json" ? 1 : 0;
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the row's child gets SIGTERM
    std::error_code ec;
    done = 0;
    for (const auto& e : fs::directory_iterator(records, ec)) done += e.path().extension() == ".json" ? 1 : 0;
    ASSERT_GT(done, 0);
    ASSERT_LT(done, rows) << "every row finished before the kill: nothing to resume";

    const auto r = test::run_command(batch_command(file, ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto summary = read_jsonl(file.parent_path() / "takes.batch/summary-0-of-1.jsonl");
    EXPECT_EQ(count_status(summary, "skipped"), done) << r.output;
    EXPECT_EQ(count_status(summary, "done"), rows - done) << r.output;
    // Whatever the kill interrupted was finished: the same bytes as a run that was never killed.
    const fs::path clean = write_manifest_in("batch_unkilled", manifest);
    ASSERT_EQ(test::run_command(batch_command(clean, "--jobs 2")).exit_code, 0);
    EXPECT_TRUE(outputs_under(file.parent_path()) == outputs_under(clean.parent_path()));
    std::printf("killed after %d of %d rows; the rerun ran %d\n", done, rows, rows - done);
}
