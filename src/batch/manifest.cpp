#include "huecap/batch/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

// One CSV record (RFC 4180 quoting, no line breaks inside a field).
std::vector<std::string> split_csv_line(const std::string& line, const std::string& file, int line_no) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false, was_quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                cell += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                cell += c;
            }
        } else if (c == '"' && trim(cell).empty() && !was_quoted) {
            cell.clear();
            quoted = was_quoted = true;
        } else if (c == ',') {
            cells.push_back(was_quoted ? cell : trim(cell));
            cell.clear();
            was_quoted = false;
        } else if (was_quoted && c != ' ' && c != '\t') {
            throw ParseError(file, at_line(line_no), "text after a closing quote in column " + std::to_string(cells.size() + 1));
        } else if (!was_quoted) {
            cell += c;
        }
    }
    if (quoted) throw ParseError(file, at_line(line_no), "a quote opened in column " + std::to_string(cells.size() + 1) + " is not closed");
    cells.push_back(was_quoted ? cell : trim(cell));
    return cells;
}

// Options whose value is a file the subcommand writes, by command. The output column names the
// main output; solve may write more (several -o, --angles, --report).
const std::map<std::string, std::set<std::string>>& output_options() {
    static const std::map<std::string, std::set<std::string>> options{
        {"convert", {}},
        {"solve", {"-o", "--output", "--angles", "--report"}},
        {"capture", {"-o", "--output"}},
        {"render", {"-o", "--frames", "--video"}},
    };
    return options;
}

// Options the batch itself sets from the columns, which args must not repeat.
const std::map<std::string, std::set<std::string>>& column_options() {
    static const std::map<std::string, std::set<std::string>> options{
        {"convert", {}},
        {"solve", {}},
        {"capture", {"-o", "--output", "--left", "--right", "--rig"}},
        {"render", {"-o", "--frames", "--video"}},
    };
    return options;
}

// "--angles=x.csv" -> ("--angles", "x.csv"); "--angles" -> ("--angles", nullopt).
std::pair<std::string, std::optional<std::string>> option_name(const std::string& word) {
    if (word.rfind("--", 0) == 0) {
        const auto eq = word.find('=');
        if (eq != std::string::npos) return {word.substr(0, eq), word.substr(eq + 1)};
    }
    return {word, std::nullopt};
}

fs::path absolute_in(const fs::path& folder, const std::string& path) {
    const fs::path p(path);
    return (p.is_absolute() ? p : folder / p).lexically_normal();
}

fs::path view_in(const fs::path& take, const std::string& side) {
    for (const char* ext : {".mp4", ".mkv", ".avi", ".mov"})
        if (fs::is_regular_file(take / (side + ext))) return take / (side + ext);
    return take / side;  // a folder of images
}

std::string video_extension(const std::string& output) {
    return lower(fs::path(output).extension().string());
}

}  // namespace

std::vector<std::string> split_command_words(const std::string& text) {
    std::vector<std::string> words;
    std::string word;
    bool in_word = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\'') {
            const auto end = text.find('\'', i + 1);
            if (end == std::string::npos) throw Error("args '" + text + "': a ' quote is not closed");
            word += text.substr(i + 1, end - i - 1);
            in_word = true;
            i = end;
        } else if (c == '"') {
            std::size_t j = i + 1;
            for (; j < text.size() && text[j] != '"'; ++j) {
                if (text[j] == '\\' && j + 1 < text.size() && (text[j + 1] == '"' || text[j + 1] == '\\')) ++j;
                word += text[j];
            }
            if (j >= text.size()) throw Error("args '" + text + "': a \" quote is not closed");
            in_word = true;
            i = j;
        } else if (c == '\\' && i + 1 < text.size()) {
            word += text[++i];
            in_word = true;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            if (in_word) words.push_back(word);
            word.clear();
            in_word = false;
        } else {
            word += c;
            in_word = true;
        }
    }
    if (in_word) words.push_back(word);
    return words;
}

BatchManifest read_batch_manifest(const fs::path& path) {
    BatchManifest manifest;
    manifest.file = fs::absolute(path).lexically_normal();
    manifest.folder = manifest.file.parent_path();
    const std::string file = path.string();
    std::string text = read_file(path);
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a spreadsheet's byte-order mark

    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    bool have_header = false;
    std::map<fs::path, int> writer_line;  // output -> the line of the row that writes it
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        std::vector<std::string> cells = split_csv_line(line, file, line_no);
        if (!have_header) {
            const std::vector<std::string> expected{"command", "input", "output", "args"};
            std::vector<std::string> got;
            for (const auto& c : cells) got.push_back(lower(c));
            if (got != expected && got != std::vector<std::string>(expected.begin(), expected.end() - 1))
                throw ParseError(file, at_line(line_no), "expected the header command,input,output,args, found '" + line + "'");
            have_header = true;
            continue;
        }
        if (cells.size() < 3 || cells.size() > 4)
            throw ParseError(file, at_line(line_no), "expected 4 columns (command,input,output,args), found " +
                                                         std::to_string(cells.size()));
        BatchRow row;
        row.index = static_cast<int>(manifest.rows.size());
        row.line = line_no;
        row.command = lower(cells[0]);
        row.input = cells[1];
        row.output = cells[2];
        row.args = cells.size() > 3 ? cells[3] : std::string();
        const auto known = output_options().find(row.command);
        if (known == output_options().end())
            throw ParseError(file, at_line(line_no), "unknown command '" + cells[0] + "': expected convert, solve, capture or render");
        if (row.input.empty()) throw ParseError(file, at_line(line_no), "the input column is empty");
        if (row.output.empty()) throw ParseError(file, at_line(line_no), "the output column is empty");
        if (row.command == "render") {
            const std::string ext = video_extension(row.output);
            if (ext != ".mp4" && ext != ".mkv" && ext != ".mov" && ext != ".avi")
                throw ParseError(file, at_line(line_no), "render writes a video in batch: the output '" + row.output +
                                                             "' should end in .mp4");
        }
        try {
            row.arg_words = split_command_words(row.args);
        } catch (const Error& e) {
            throw ParseError(file, at_line(line_no), e.what());
        }
        row.input_path = absolute_in(manifest.folder, row.input);
        row.outputs.push_back(absolute_in(manifest.folder, row.output));
        const auto& forbidden = column_options().at(row.command);
        for (std::size_t w = 0; w < row.arg_words.size(); ++w) {
            auto [name, value] = option_name(row.arg_words[w]);
            if (forbidden.count(name))
                throw ParseError(file, at_line(line_no), "args give " + name + ", which the " +
                                                             (name == "--left" || name == "--right" || name == "--rig" ? "input" : "output") +
                                                             " column already sets for " + row.command);
            if (!known->second.count(name)) continue;
            if (!value) {
                if (w + 1 >= row.arg_words.size())
                    throw ParseError(file, at_line(line_no), "args end with " + name + ", which needs a file name");
                value = row.arg_words[++w];
            }
            row.outputs.push_back(absolute_in(manifest.folder, *value));
        }
        for (const fs::path& out : row.outputs) {
            const auto [it, fresh] = writer_line.emplace(out, line_no);
            if (!fresh)
                throw ParseError(file, at_line(line_no), out.string() + " is also written by line " + std::to_string(it->second) +
                                                             ": every output must be written by one row only");
        }
        manifest.rows.push_back(std::move(row));
    }
    if (!have_header) throw ParseError(file, "", "empty manifest: expected the header command,input,output,args");
    // A row's input must not be another row's output: shards run in any order.
    for (const BatchRow& row : manifest.rows) {
        const auto it = writer_line.find(row.input_path);
        if (it != writer_line.end())
            throw ParseError(file, at_line(row.line), row.input + " is the output of line " + std::to_string(it->second) +
                                                         ": rows run in any order, so one row cannot read another's output");
    }
    return manifest;
}

std::vector<std::string> batch_row_command(const BatchRow& row) {
    const std::string in = row.input_path.string(), out = row.outputs.front().string();
    std::vector<std::string> cmd;
    if (row.command == "convert") {
        cmd = {"convert", in, out};
    } else if (row.command == "solve") {
        cmd = {"solve", in, "-o", out, "--quiet"};
    } else if (row.command == "capture") {
        cmd = {"capture", "--left", view_in(row.input_path, "left").string(), "--right",
               view_in(row.input_path, "right").string(), "--rig", (row.input_path / "rig.json").string(), "-o", out, "--quiet"};
    } else {  // render
        cmd = {"render", in, "--video", out};
    }
    cmd.insert(cmd.end(), row.arg_words.begin(), row.arg_words.end());
    return cmd;
}

std::vector<fs::path> batch_row_inputs(const BatchRow& row, const fs::path& folder) {
    std::set<fs::path> inputs;
    std::error_code ec;
    if (row.command == "capture" && fs::is_directory(row.input_path, ec)) {
        for (const char* side : {"left", "right"}) {
            const fs::path view = view_in(row.input_path, side);
            if (fs::is_directory(view, ec)) {
                for (const auto& e : fs::directory_iterator(view, ec))
                    if (e.is_regular_file()) inputs.insert(e.path());
            } else {
                inputs.insert(view);
            }
        }
        inputs.insert(row.input_path / "rig.json");
    } else {
        inputs.insert(row.input_path);
    }
    const std::set<fs::path> outputs(row.outputs.begin(), row.outputs.end());
    for (const std::string& word : row.arg_words) {
        const std::string value = option_name(word).second.value_or(word);
        if (value.empty() || value[0] == '-') continue;
        const fs::path p = absolute_in(folder, value);
        if (!outputs.count(p) && fs::is_regular_file(p, ec)) inputs.insert(p);
    }
    return {inputs.begin(), inputs.end()};
}

}  // namespace huecap
