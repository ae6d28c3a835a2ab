// Batch manifests: the CSV as spreadsheets and editors write it (BOM, CRLF, comments, quoted
// args), every malformed form refused with its line, outputs named twice refused up front,
// command-line splitting, shard selection from Slurm and Kubernetes variables, and the content
// hash seeing any changed byte.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>

#include "huecap/atomic_file.hpp"
#include "huecap/batch/content_hash.hpp"
#include "huecap/batch/manifest.hpp"
#include "huecap/batch/row_record.hpp"
#include "huecap/batch/shard.hpp"
#include "huecap/error.hpp"
#include "support/test_support.hpp"

using namespace huecap;
namespace fs = std::filesystem;

namespace {

const std::string kRows =
    "command,input,output,args\n"
    "convert,c3d/a.c3d,out/a.trc,\n"
    "# a comment line\n"
    "\n"
    "solve,c3d/a.c3d,out/a.glb,\"--markerset cmu41 --angles out/a_angles.csv --report=out/a.json\"\n"
    "render,out/b.bvh,out/b.mp4,\"--size 320x240 --trails l_ankle,r_ankle\"\n"
    "capture,takes/walk,out/walk.trc,--markerset paper15\n";

fs::path write_manifest(const std::string& name, const std::string& text) {
    const fs::path dir = test::scratch_dir("batch_manifest_" + name);
    write_file_atomically(dir / "takes.csv", text);
    return dir / "takes.csv";
}

// The message of the ParseError reading `text` throws ("" when it reads).
std::string error_of(const std::string& text) {
    const fs::path file = write_manifest("error", text);
    try {
        read_batch_manifest(file);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) s.replace(at, from.size(), to);
    return s;
}

}  // namespace

TEST(BatchManifest, ReadsRowsOutputsAndArgs) {
    const fs::path file = write_manifest("rows", kRows);
    const BatchManifest m = read_batch_manifest(file);
    ASSERT_EQ(m.rows.size(), 4u);
    const fs::path dir = file.parent_path();
    EXPECT_EQ(m.rows[0].command, "convert");
    EXPECT_EQ(m.rows[0].line, 2);
    EXPECT_EQ(m.rows[1].line, 5);
    EXPECT_EQ(m.rows[1].index, 1);
    EXPECT_EQ(m.rows[0].input_path, dir / "c3d/a.c3d");
    // solve's extra outputs (--angles VALUE and --report=VALUE) belong to the row.
    ASSERT_EQ(m.rows[1].outputs.size(), 3u);
    EXPECT_EQ(m.rows[1].outputs[1], dir / "out/a_angles.csv");
    EXPECT_EQ(m.rows[1].outputs[2], dir / "out/a.json");
    // A quoted cell keeps its comma; the words split as a shell would.
    EXPECT_EQ(m.rows[2].arg_words, (std::vector<std::string>{"--size", "320x240", "--trails", "l_ankle,r_ankle"}));
    const std::vector<std::string> capture = batch_row_command(m.rows[3]);
    ASSERT_GE(capture.size(), 9u);
    EXPECT_EQ(capture[0], "capture");
    EXPECT_EQ(capture[2], (dir / "takes/walk/left").string());  // no left.mp4 there: a folder of images
    EXPECT_EQ(capture.back(), "paper15");
    EXPECT_EQ(batch_row_command(m.rows[2])[2], "--video");
}

TEST(BatchManifest, EditorVariantsReadTheSame) {
    const BatchManifest plain = read_batch_manifest(write_manifest("plain", kRows));
    // Byte-order mark, CRLF line ends, upper-case header, spaces around cells, no args column.
    const std::vector<std::string> variants{
        "\xEF\xBB\xBF" + kRows,
        replace_all(kRows, "\n", "\r\n"),
        replace_all(kRows, "command,input,output,args", "Command, Input , OUTPUT,args"),
        replace_all(replace_all(kRows, ",", " , "), "\" , \"", "\",\""),
    };
    for (std::size_t v = 0; v < variants.size(); ++v) {
        SCOPED_TRACE("variant " + std::to_string(v));
        const BatchManifest m = read_batch_manifest(write_manifest("variant", variants[v]));
        ASSERT_EQ(m.rows.size(), plain.rows.size());
        for (std::size_t r = 0; r < m.rows.size(); ++r) {
            EXPECT_EQ(m.rows[r].command, plain.rows[r].command);
            EXPECT_EQ(m.rows[r].input, plain.rows[r].input);
            EXPECT_EQ(m.rows[r].output, plain.rows[r].output);
            if (v != 3) {
                EXPECT_EQ(m.rows[r].arg_words, plain.rows[r].arg_words);
            }
        }
    }
    const BatchManifest three = read_batch_manifest(write_manifest("three", "command,input,output\nconvert,a.bvh,b.glb\n"));
    ASSERT_EQ(three.rows.size(), 1u);
    EXPECT_TRUE(three.rows[0].arg_words.empty());
}

TEST(BatchManifest, RefusesMalformedManifestsNamingTheLine) {
    const std::string header = "command,input,output,args\n";
    const std::map<std::string, std::string> cases{
        {"", "empty manifest"},
        {"input,output\nconvert,a,b\n", "line 1: expected the header"},
        {header + "convert,a.bvh\n", "line 2: expected 4 columns"},
        {header + "convert,a.bvh,b.glb,x,y\n", "line 2: expected 4 columns"},
        {header + "export,a.bvh,b.glb,\n", "line 2: unknown command 'export'"},
        {header + "convert,a.bvh,b.glb,\"--units cm\n", "line 2: a quote opened in column 4"},
        {header + "convert,a.bvh,b.glb,--units 'cm\n", "line 2: args '--units 'cm': a ' quote is not closed"},
        {header + "convert,,b.glb,\n", "line 2: the input column is empty"},
        {header + "convert,a.bvh,,\n", "line 2: the output column is empty"},
        {header + "render,a.bvh,frames/,\n", "line 2: render writes a video"},
        {header + "render,a.bvh,a.mp4,--video b.mp4\n", "line 2: args give --video"},
        {header + "capture,take,a.trc,--rig other.json\n", "line 2: args give --rig"},
        {header + "solve,a.c3d,a.glb,--angles\n", "line 2: args end with --angles"},
        {header + "convert,a.bvh,b.glb,\"x\"y\n", "line 2: text after a closing quote"},
    };
    for (const auto& [text, expected] : cases) {
        const std::string error = error_of(text);
        EXPECT_NE(error.find(expected), std::string::npos) << "manifest:\n" << text << "\nerror: " << error;
        EXPECT_NE(error.find("takes.csv"), std::string::npos) << error;
    }
}

TEST(BatchManifest, RefusesAnOutputWrittenTwice) {
    const std::string header = "command,input,output,args\nconvert,a.bvh,out/a.glb,\n";
    // The same file spelled differently, or named by another row's extra output, is one output.
    for (const char* second : {"convert,b.bvh,out/a.glb,", "convert,b.bvh,out/./a.glb,", "convert,b.bvh,x/../out/a.glb,",
                                      "solve,c.c3d,out/c.glb,-o out/a.glb", "solve,c.c3d,out/c.glb,--report=out/a.glb"}) {
        const std::string error = error_of(header + second + "\n");
        EXPECT_NE(error.find("line 3: "), std::string::npos) << second << ": " << error;
        EXPECT_NE(error.find("also written by line 2"), std::string::npos) << second << ": " << error;
    }
    const std::string error = error_of(header + "solve,out/a.glb,out/b.bvh,\n");
    EXPECT_NE(error.find("line 3: out/a.glb is the output of line 2"), std::string::npos) << error;
    EXPECT_EQ(error_of(header + "convert,a.bvh,out/b.glb,\n"), "");
}

TEST(BatchManifest, SplitsCommandLinesLikeAShell) {
    const std::map<std::string, std::vector<std::string>> cases{
        {"", {}},
        {"   ", {}},
        {"--markerset cmu41", {"--markerset", "cmu41"}},
        {"  -o  'my take.glb'\t--lowpass 6 ", {"-o", "my take.glb", "--lowpass", "6"}},
        {"--name \"say \\\"hi\\\"\"", {"--name", "say \"hi\""}},
        {"a\\ b c", {"a b", "c"}},
        {"x''y \"\"", {"xy", ""}},
    };
    for (const auto& [text, words] : cases) EXPECT_EQ(split_command_words(text), words) << text;
    EXPECT_THROW(split_command_words("\"open"), Error);
}

TEST(BatchShard, ParsesIndexOfCount) {
    const BatchShard s = parse_batch_shard("2/3");
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 3);
    EXPECT_TRUE(s.contains(5));
    EXPECT_FALSE(s.contains(4));
    for (const char* bad : {"3/3", "-1/3", "0/0", "1", "a/b", "1/2/3", "1/ 2", ""})
        EXPECT_THROW(parse_batch_shard(bad), Error) << bad;
    // Every row lands in exactly one shard, for every count.
    for (int n = 1; n <= 7; ++n)
        for (int row = 0; row < 30; ++row) {
            int owners = 0;
            for (int i = 0; i < n; ++i) owners += BatchShard{i, n}.contains(row) ? 1 : 0;
            EXPECT_EQ(owners, 1);
        }
}

TEST(BatchShard, AutoReadsSlurmAndKubernetes) {
    auto env = [](std::map<std::string, std::string> vars) -> EnvironmentLookup {
        return [vars](const std::string& name) -> std::optional<std::string> {
            const auto it = vars.find(name);
            if (it == vars.end()) return std::nullopt;
            return it->second;
        };
    };
    BatchShard s = parse_batch_shard("auto", env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}));
    EXPECT_EQ(s.label(), "1/3");
    // --array=1-3 numbers its tasks 1, 2, 3.
    s = parse_batch_shard("auto", env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}}));
    EXPECT_EQ(s.label(), "2/3");
    s = parse_batch_shard("auto", env({{"JOB_COMPLETION_INDEX", "4"}, {"HUECAP_SHARDS", "5"}}));
    EXPECT_EQ(s.label(), "4/5");
    const std::vector<std::map<std::string, std::string>> bad{
        {},
        {{"SLURM_ARRAY_TASK_ID", "1"}},
        {{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}},
        {{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}},
        {{"JOB_COMPLETION_INDEX", "0"}},
        {{"JOB_COMPLETION_INDEX", "2"}, {"HUECAP_SHARDS", "2"}},
    };
    for (const auto& vars : bad) {
        try {
            parse_batch_shard("auto", env(vars));
            ADD_FAILURE() << "accepted " << vars.size() << " variables";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("--shard auto"), std::string::npos) << e.what();
        }
    }
}

TEST(BatchContentHash, SeesEveryChangedByte) {
    const fs::path dir = test::scratch_dir("batch_hash");
    std::mt19937 random(7);
    for (std::size_t size : {0u, 1u, 7u, 8u, 9u, 1000u, (1u << 20) + 3u}) {
        std::string bytes(size, '\0');
        for (char& c : bytes) c = static_cast<char>(random());
        write_file_atomically(dir / "a.bin", bytes);
        const std::string base = hash_files({dir / "a.bin"});
        EXPECT_EQ(base.size(), 16u);
        EXPECT_EQ(hash_files({dir / "a.bin"}), base);
        for (int k = 0; k < 8 && size > 0; ++k) {
            std::string changed = bytes;
            changed[random() % size] ^= static_cast<char>(1 << (k % 8));
            write_file_atomically(dir / "a.bin", changed);
            EXPECT_NE(hash_files({dir / "a.bin"}), base) << "size " << size;
        }
        write_file_atomically(dir / "a.bin", bytes + std::string(1, '\0'));  // one more zero byte
        EXPECT_NE(hash_files({dir / "a.bin"}), base) << "size " << size;
        write_file_atomically(dir / "a.bin", bytes);
    }
    EXPECT_NE(hash_files({dir / "a.bin"}), hash_files({dir / "missing.bin"}));
    EXPECT_NE(hash_text("take1"), hash_text("take2"));
}

TEST(BatchRecord, MatchesOnlyTheSameWork) {
    const fs::path file = write_manifest("record", "command,input,output,args\nconvert,in.bvh,out.glb,--mesh box\n");
    const fs::path dir = file.parent_path();
    write_file_atomically(dir / "in.bvh", "HIERARCHY\n");
    write_file_atomically(dir / "out.glb", "glTF....");
    const BatchManifest m = read_batch_manifest(file);
    BatchRowRecord r = expected_record(m, m.rows[0], "huecap 1");
    r.outputs.emplace_back((dir / "out.glb").string(), 8);
    write_row_record(batch_record_path(m, m.rows[0]), r);
    const auto back = read_row_record(batch_record_path(m, m.rows[0]));
    ASSERT_TRUE(back);
    EXPECT_TRUE(record_matches(*back, expected_record(m, m.rows[0], "huecap 1")));
    EXPECT_FALSE(record_matches(*back, expected_record(m, m.rows[0], "huecap 2")));  // another version
    write_file_atomically(dir / "in.bvh", "HIERARCHY \n");                           // another input
    EXPECT_FALSE(record_matches(*back, expected_record(m, m.rows[0], "huecap 1")));
    write_file_atomically(dir / "in.bvh", "HIERARCHY\n");
    EXPECT_TRUE(record_matches(*back, expected_record(m, m.rows[0], "huecap 1")));
    write_file_atomically(dir / "out.glb", "glTF");  // an output cut short
    EXPECT_FALSE(record_matches(*back, expected_record(m, m.rows[0], "huecap 1")));
    write_file_atomically(batch_record_path(m, m.rows[0]), "{\"command\":");  // a broken record
    EXPECT_FALSE(read_row_record(batch_record_path(m, m.rows[0])));
}
