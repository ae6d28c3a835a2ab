// huecap batch on a real Slurm: the test starts a single-node cluster on this machine
// (scripts/slurm/local_cluster.sh: munged, slurmctld, slurmd), submits a 3-task job array of
// scripts/slurm/huecap_batch.sbatch over a small manifest of real recordings, waits for it and
// checks the outputs are byte-identical to a local `--shard 0/1` run. Both runs use huecap as
// cluster nodes get it: installed into a prefix (`cmake --install`), finding its data in
// <prefix>/share/huecap, with HUECAP_SKELETONS unset. Skips with a message where Slurm cannot
// start (not root, not installed).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "huecap/atomic_file.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) { return test::shell_quote(p.string()); }

// huecap installed into a fresh prefix, as a cluster node has it.
fs::path installed_huecap() {
    const fs::path prefix = test::scratch_dir("batch_slurm_prefix");
    const char* build = std::getenv("HUECAP_BUILD_DIR");
    const auto r = test::run_command(q(HUECAP_CMAKE) + " --install " + q(build ? build : HUECAP_BUILD_TREE) +
                                     " --prefix " + q(prefix));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return prefix / "bin" / "huecap";
}

std::map<std::string, std::string> outputs_under(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir / "out"))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
    return files;
}

// Starts the cluster in a fresh folder and stops it when the test ends, whatever happens.
class LocalSlurm {
public:
    LocalSlurm() {
        char pattern[] = "/tmp/huecap-slurm-XXXXXX";  // short: munge's socket path must fit 108 bytes
        if (::mkdtemp(pattern)) dir_ = pattern;
        port_ = 17000 + 2 * (::getpid() % 500);
    }
    ~LocalSlurm() {
        if (!dir_.empty()) {
            test::run_command(q(script()) + " stop " + q(dir_));
            std::error_code ec;
            fs::remove_all(dir_, ec);
        }
    }
    // Empty when the cluster is up; else why it is not.
    std::string start() {
        if (dir_.empty()) return "cannot create a folder under /tmp";
        if (::geteuid() != 0) return "not root (slurmd runs jobs as their user)";
        const auto r = test::run_command("HUECAP_SLURM_PORT=" + std::to_string(port_) + " " + q(script()) + " start " + q(dir_));
        if (r.exit_code != 0) return r.output;
        return {};
    }
    std::string env() const { return "SLURM_CONF=" + q(dir_ / "slurm.conf") + " "; }
    const fs::path& dir() const { return dir_; }

private:
    static fs::path script() { return test::scripts_dir() / "slurm/local_cluster.sh"; }
    fs::path dir_;
    int port_ = 0;
};

}  // namespace

TEST(BatchSlurm, ThreeTaskArrayMatchesALocalRun) {
    HUECAP_REQUIRE_DATA(cmu_85_02, "c3d/cmu_85_02.c3d");
    const fs::path data = cmu_85_02.parent_path().parent_path();
    std::string manifest = "command,input,output,args\n";
    manifest += "convert," + (data / "c3d/cmu_85_02.c3d").string() + ",out/cmu_85_02.trc,\n";
    manifest += "convert," + (data / "c3d/c3d.org_sample01/Eb015pr.c3d").string() + ",out/Eb015pr.csv,\n";
    manifest += "convert," + (data / "bvh/bandai_dataset-2_walk-turn-left_normal_001.bvh").string() + ",out/turn.glb,--mesh none\n";
    manifest += "convert," + (data / "bvh/cmu_131_01.bvh").string() + ",out/cmu_131_01.bvh,--input-units cmu\n";
    manifest += "solve," + (data / "trc/motek_T_pose_cmu41.trc").string() + ",out/motek.glb,--markerset cmu41\n";
    manifest += "convert," + (data / "trc/subject01_walk1.trc").string() + ",out/walk1.c3d,\n";

    LocalSlurm slurm;
    const std::string why = slurm.start();
    if (!why.empty()) GTEST_SKIP() << "Slurm cannot start here: " << why;

    const fs::path cluster_run = test::scratch_dir("batch_slurm_array"), local_run = test::scratch_dir("batch_slurm_local");
    write_file_atomically(cluster_run / "takes.csv", manifest);
    write_file_atomically(local_run / "takes.csv", manifest);
    const fs::path huecap = installed_huecap();
    ASSERT_TRUE(fs::exists(huecap));
    const auto local = test::run_command("env -u HUECAP_SKELETONS " + q(huecap) + " batch " + q(local_run / "takes.csv") + " --shard 0/1");
    ASSERT_EQ(local.exit_code, 0) << local.output;

    const auto start = std::chrono::steady_clock::now();
    const std::string submit = slurm.env() + "HUECAP=" + q(huecap) + " env -u HUECAP_SKELETONS sbatch --wait --array=0-2 --cpus-per-task=1" +
                               " --chdir " + q(cluster_run) + " --output " + q(cluster_run / "task-%a.out") + " " +
                               q(test::scripts_dir() / "slurm/huecap_batch.sbatch") + " " + q(cluster_run / "takes.csv");
    const auto r = test::run_command(submit);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string task_logs;
    for (int t = 0; t < 3; ++t)
        if (fs::exists(cluster_run / ("task-" + std::to_string(t) + ".out")))
            task_logs += read_file(cluster_run / ("task-" + std::to_string(t) + ".out"));
    ASSERT_EQ(r.exit_code, 0) << submit << "\n" << r.output << "\n" << task_logs;
    std::printf("3-task Slurm array over %d rows: %.2f s from sbatch to the last task's end\n", 6, seconds);

    for (int t = 0; t < 3; ++t) {
        const fs::path summary = cluster_run / ("takes.batch/summary-" + std::to_string(t) + "-of-3.jsonl");
        ASSERT_TRUE(fs::exists(summary)) << "array task " << t << " wrote no summary\n" << task_logs;
    }
    const auto expected = outputs_under(local_run), got = outputs_under(cluster_run);
    ASSERT_EQ(got.size(), expected.size()) << task_logs;
    ASSERT_EQ(expected.size(), 6u);
    for (const auto& [name, bytes] : expected) {
        ASSERT_TRUE(got.count(name)) << name;
        EXPECT_TRUE(got.at(name) == bytes) << name << " differs between the Slurm array and the local run";
    }
}
