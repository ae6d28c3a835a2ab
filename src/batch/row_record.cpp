#include "huecap/batch/row_record.hpp"

#include <cctype>
#include <nlohmann/json.hpp>

#include "huecap/atomic_file.hpp"
#include "huecap/batch/content_hash.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

// A file name from the output column: readable, unique per output (the manifest refuses an
// output named twice) and free of separators.
std::string row_file_stem(const BatchRow& row) {
    std::string stem;
    for (char c : row.output_key()) stem += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
    // Two outputs that differ only in punctuation get different names through the hash.
    return stem + "-" + hash_text(row.output_key()).substr(0, 8);
}

}  // namespace

fs::path batch_state_dir(const BatchManifest& manifest) {
    return manifest.folder / (manifest.file.stem().string() + ".batch");
}

fs::path batch_record_path(const BatchManifest& manifest, const BatchRow& row) {
    return batch_state_dir(manifest) / "records" / (row_file_stem(row) + ".json");
}

fs::path batch_log_path(const BatchManifest& manifest, const BatchRow& row) {
    return batch_state_dir(manifest) / "logs" / (row_file_stem(row) + ".log");
}

BatchRowRecord expected_record(const BatchManifest& manifest, const BatchRow& row, const std::string& version) {
    BatchRowRecord r;
    r.command = row.command;
    r.input = row.input;
    r.output = row.output;
    r.args = row.args;
    r.version = version;
    r.input_hash = hash_files(batch_row_inputs(row, manifest.folder));
    return r;
}

std::optional<BatchRowRecord> read_row_record(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
    try {
        const nlohmann::json j = nlohmann::json::parse(read_file(file));
        BatchRowRecord r;
        r.command = j.at("command");
        r.input = j.at("input");
        r.output = j.at("output");
        r.args = j.at("args");
        r.input_hash = j.at("input_hash");
        r.version = j.at("version");
        r.seconds = j.value("seconds", 0.0);
        for (const auto& o : j.at("outputs")) r.outputs.emplace_back(o.at("path"), o.at("bytes"));
        return r;
    } catch (const std::exception&) {
        return std::nullopt;  // unreadable: run the row again
    }
}

void write_row_record(const fs::path& file, const BatchRowRecord& r) {
    nlohmann::json j{{"command", r.command}, {"input", r.input},   {"output", r.output},
                     {"args", r.args},       {"input_hash", r.input_hash}, {"version", r.version},
                     {"seconds", r.seconds}, {"outputs", nlohmann::json::array()}};
    for (const auto& [path, bytes] : r.outputs) j["outputs"].push_back({{"path", path}, {"bytes", bytes}});
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);  // a failure shows when the file cannot be written
    write_file_atomically(file, j.dump(2) + "\n");
}

bool record_matches(const BatchRowRecord& found, const BatchRowRecord& expected) {
    if (found.command != expected.command || found.input != expected.input || found.output != expected.output ||
        found.args != expected.args || found.input_hash != expected.input_hash || found.version != expected.version)
        return false;
    if (found.outputs.empty()) return false;
    for (const auto& [path, bytes] : found.outputs) {
        std::error_code ec;
        const auto size = fs::file_size(path, ec);
        if (ec || size != bytes) return false;
    }
    return true;
}

}  // namespace huecap
