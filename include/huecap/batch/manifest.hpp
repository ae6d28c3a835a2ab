#pragma once
// A batch manifest: a CSV file with the header `command,input,output,args`, one job a row.
// `command` is convert, solve, capture or render; `args` is the rest of that subcommand's
// command line (words split as a shell would, with '...' and "..." quoting); paths are
// relative to the manifest's folder. Blank lines and lines starting with # are ignored.
// A capture row's input is a take folder holding left and right views (left.mp4 or left/,
// right.mp4 or right/) and rig.json, as `huecap synth` writes it.
#include <filesystem>
#include <string>
#include <vector>

namespace huecap {

struct BatchRow {
    int index = 0;  // 0-based among the manifest's job rows: shard I of N runs index % N == I
    int line = 0;   // line in the manifest, for messages
    std::string command, input, output, args;  // as written in the manifest
    std::vector<std::string> arg_words;        // args split into words
    std::filesystem::path input_path;          // absolute
    // Every file the row writes, absolute and normalised: the output column first, then files
    // named by output options in args (solve: -o, --angles, --report).
    std::vector<std::filesystem::path> outputs;
    // The output path as written, relative to the manifest folder: names the row's record.
    std::string output_key() const { return output; }
};

struct BatchManifest {
    std::filesystem::path file;    // absolute
    std::filesystem::path folder;  // the manifest's folder: relative paths start here
    std::vector<BatchRow> rows;
};

// Reads and checks a manifest. Throws ParseError naming the line for a malformed CSV, an
// unknown command, an output option the output column already names, or an output written by
// two rows (two shards must never write the same file). Missing inputs are not an error here:
// such a row fails alone when it runs.
BatchManifest read_batch_manifest(const std::filesystem::path& file);

// Splits a command line into words: whitespace separates, '...' is literal, "..." allows \" and
// \\, a backslash outside quotes escapes the next character. Throws Error on an open quote.
std::vector<std::string> split_command_words(const std::string& text);

// The huecap command line (after the executable) that runs one row.
std::vector<std::string> batch_row_command(const BatchRow& row);

// The files a row reads: its input (for capture, the two views and the rig) and any existing
// file an argument names (a static trial, a marker set, a rig). Sorted, absolute.
std::vector<std::filesystem::path> batch_row_inputs(const BatchRow& row, const std::filesystem::path& folder);

}  // namespace huecap
