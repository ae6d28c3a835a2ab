// Families of variants of each text format (TRC, CSV, BVH): whitespace runs, padding, CRLF, a
// byte order mark, trailing separators and columns, comments, blank and NaN cells, header/data
// count disagreements, numbers written as 1e3 and -0. Each variant of a clean file must read to
// the same data as the clean file, or be refused with an error naming the line; none may read to
// different data without a note. The clean files are generated (and the real ones in
// ../shared/data join when present). The test prints the table of outcomes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/exporters/bvh_writer.hpp"
#include "huecap/exporters/marker_writers.hpp"
#include "huecap/io/bvh.hpp"
#include "huecap/io/csv.hpp"
#include "huecap/io/trc.hpp"
#include "support/test_support.hpp"

namespace {

using namespace huecap;

// ---- text surgery ---------------------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::string line;
    std::istringstream in(text);
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        out.push_back(line);
    }
    return out;
}

std::string join(const std::vector<std::string>& lines, const std::string& end = "\n") {
    std::string out;
    for (const auto& l : lines) out += l + end;
    return out;
}

std::string rtrim(const std::string& s) { return s.substr(0, s.find_last_not_of(" \t\r\n") + 1); }

// Applies `f` to every line from `first` (0-based) on.
std::string map_lines(const std::string& text, std::size_t first, const std::function<std::string(const std::string&)>& f) {
    auto lines = lines_of(text);
    for (std::size_t i = first; i < lines.size(); ++i) lines[i] = f(lines[i]);
    return join(lines);
}

// Replaces each whole number token (digits, optional point and decimals) of `line` by `f(token)`.
std::string map_numbers(const std::string& line, const std::function<std::string(const std::string&)>& f) {
    static const std::regex number(R"((^|[\s,])(-?[0-9]+(\.[0-9]+)?)(?=$|[\s,]))");
    std::string out;
    auto begin = std::sregex_iterator(line.begin(), line.end(), number);
    std::size_t at = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
        const auto& m = *it;
        const std::size_t start = static_cast<std::size_t>(m.position(2));
        out += line.substr(at, start - at) + f(m.str(2));
        at = start + m.length(2);
    }
    return out + line.substr(at);
}

// "12.345" -> "12345e-3", "7" -> "0.7e1": the same value written with an exponent.
std::string with_exponent(const std::string& token) {
    const std::size_t dot = token.find('.');
    if (dot == std::string::npos) return token + ".0e0";
    const std::string digits = token.substr(0, dot) + token.substr(dot + 1);
    return digits + "e-" + std::to_string(token.size() - dot - 1);
}

std::string negative_zero(const std::string& token) {
    return std::stod(token) == 0.0 && token[0] != '-' ? "-" + token : token;
}

// ---- outcomes -------------------------------------------------------------------------------

enum class Expect { Same, Refused };

struct Variant {
    std::string name;
    Expect expect;
    std::function<std::string(const std::string&)> make;
};

struct Row {
    int variants = 0, identical = 0, identical_with_notes = 0, refused = 0;
    std::map<std::string, int> messages;  // refusal messages, file and line cut off
};

// The message without "file: line N: " and with numbers replaced, to group refusals.
std::string message_kind(const std::string& what) {
    std::string m = std::regex_replace(what, std::regex(R"(^.*?: line [0-9]+: )"), "");
    m = std::regex_replace(m, std::regex(R"('[^']*')"), "'...'");
    m = std::regex_replace(m, std::regex(R"([0-9]+(\.[0-9]+)?)"), "N");
    return m.substr(0, 70);
}

std::map<std::string, Row>& table() {
    static std::map<std::string, Row> rows;
    return rows;
}

bool same_markers(const MarkerSequence& a, const MarkerSequence& b) {
    if (a.names != b.names || a.frame_count() != b.frame_count() || a.rate != b.rate || a.first_frame != b.first_frame)
        return false;
    for (std::size_t k = 0; k < a.positions.size(); ++k) {
        const auto &p = a.positions[k], &q = b.positions[k];
        for (int i = 0; i < 3; ++i)
            if (!(p[i] == q[i] || (std::isnan(p[i]) && std::isnan(q[i])))) return false;
    }
    return true;
}

bool same_clip(const Clip& a, const Clip& b) {
    if (a.joint_count() != b.joint_count() || a.frame_count() != b.frame_count() || a.rate != b.rate) return false;
    for (int j = 0; j < a.joint_count(); ++j)
        if (a.skeleton.joints[j].name != b.skeleton.joints[j].name || a.skeleton.joints[j].offset != b.skeleton.joints[j].offset ||
            a.skeleton.joints[j].channels != b.skeleton.joints[j].channels)
            return false;
    for (std::size_t k = 0; k < a.rotations.size(); ++k)
        if (a.translations[k] != b.translations[k] || !a.rotations[k].coeffs().isApprox(b.rotations[k].coeffs(), 0))
            return false;
    return true;
}

// Reads `text` with `read` (which fills a value and notes), compares with `clean`, records the
// outcome in `row` and checks it against the variant's expectation.
template <class T>
void judge(const std::string& source, const Variant& v, const T& clean, const std::string& text,
           const std::function<T(const std::string&, std::vector<std::string>&)>& read,
           const std::function<bool(const T&, const T&)>& same, Row& row) {
    ++row.variants;
    std::vector<std::string> notes;
    try {
        const T got = read(text, notes);
        const bool identical = same(got, clean);
        EXPECT_TRUE(identical) << source << " / " << v.name << ": reads to different data"
                               << (notes.empty() ? " without a note" : " (with notes: " + notes[0] + ")");
        EXPECT_EQ(v.expect, Expect::Same) << source << " / " << v.name << ": expected a refusal, read identically";
        if (identical) ++(notes.empty() ? row.identical : row.identical_with_notes);
    } catch (const ParseError& e) {
        const std::string what = e.what();
        EXPECT_TRUE(std::regex_search(what, std::regex(": line [0-9]+: "))) << source << " / " << v.name << ": " << what;
        EXPECT_EQ(v.expect, Expect::Refused) << source << " / " << v.name << ": refused: " << what;
        ++row.refused;
        ++row.messages[message_kind(what)];
    }
}

void print_row(const std::string& format) {
    const Row& r = table()[format];
    std::printf("\n%-5s %8s %10s %17s %8s\n", "fmt", "variants", "identical", "identical+notes", "refused");
    {
        std::printf("%-5s %8d %10d %17d %8d\n", format.c_str(), r.variants, r.identical, r.identical_with_notes, r.refused);
        for (const auto& [m, n] : r.messages) std::printf("      refused x%-3d %s\n", n, m.c_str());
    }
}

// ---- clean files ----------------------------------------------------------------------------

// A take of `markers` markers over `frames` frames with some samples missing, seeded.
MarkerSequence generated_take(int markers, int frames, unsigned seed) {
    MarkerSequence seq;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-1.5f, 1.5f);
    std::bernoulli_distribution gap(0.1);
    for (int m = 0; m < markers; ++m) seq.names.push_back("M" + std::to_string(m + 1));
    seq.rate = 100.0;
    seq.first_frame = 1;
    for (int f = 0; f < frames; ++f)
        for (int m = 0; m < markers; ++m)
            seq.positions.push_back(gap(rng) ? missing_position() : Eigen::Vector3f(pos(rng), pos(rng), 0.0f));
    return seq;
}

std::string written(const std::function<void(const std::filesystem::path&)>& write, const std::string& name) {
    const auto path = test::scratch_dir("text_variants") / name;
    write(path);
    return read_file(path);
}


// ---- TRC ------------------------------------------------------------------------------------

std::vector<Variant> trc_variants() {
    const auto data_from = [](const std::string& t) {  // 0-based index of the first data row
        const auto lines = lines_of(t);
        return lines.size() > 4 && lines[4].find('X') != std::string::npos ? 5u : 4u;
    };
    auto header_line = [](const std::string& t, std::size_t i, const std::function<std::string(const std::string&)>& f) {
        auto lines = lines_of(t);
        lines[i] = f(lines[i]);
        return join(lines);
    };
    std::vector<Variant> v = {
        {"crlf", Expect::Same, [](const std::string& t) { return join(lines_of(t), "\r\n"); }},
        {"bom", Expect::Same, [](const std::string& t) { return "\xEF\xBB\xBF" + t; }},
        {"trailing tabs", Expect::Same, [](const std::string& t) { return map_lines(t, 0, [](const std::string& l) { return l + "\t\t"; }); }},
        {"header values padded, tab runs", Expect::Same,
         [=](const std::string& t) {
             return header_line(t, 2, [](const std::string& l) {
                 return "  " + std::regex_replace(l, std::regex("\t"), "\t\t   ");
             });
         }},
        {"header keys separated by spaces", Expect::Same,
         [=](const std::string& t) { return header_line(t, 1, [](const std::string& l) { return std::regex_replace(l, std::regex("\t"), "   "); }); }},
        {"cells padded with spaces", Expect::Same,
         [=](const std::string& t) { return map_lines(t, data_from(t), [](const std::string& l) { return std::regex_replace(l, std::regex("\t"), " \t  "); }); }},
        {"blank lines between rows", Expect::Same,
         [=](const std::string& t) { return map_lines(t, data_from(t), [](const std::string& l) { return l + "\n\n"; }); }},
        {"numbers with exponents", Expect::Same,
         [=](const std::string& t) { return map_lines(t, data_from(t), [](const std::string& l) { return map_numbers(l, with_exponent); }); }},
        {"zeros written -0", Expect::Same,
         [=](const std::string& t) { return map_lines(t, data_from(t), [](const std::string& l) { return map_numbers(l, negative_zero); }); }},
        {"blank cells written NaN", Expect::Same,
         [=](const std::string& t) {
             return map_lines(t, data_from(t), [](const std::string& l) {
                 return std::regex_replace(l, std::regex("\t(?=\t)"), "\tNaN");
             });
         }},
        {"NumMarkers too large", Expect::Same,
         [=](const std::string& t) {
             return header_line(t, 2, [](const std::string& l) {
                 auto cells = lines_of(std::regex_replace(l, std::regex("\t"), "\n"));
                 cells[3] = std::to_string(std::stoi(cells[3]) + 7);
                 return join(cells, "\t");
             });
         }},
        {"NumFrames too small", Expect::Same,
         [=](const std::string& t) {
             return header_line(t, 2, [](const std::string& l) {
                 auto cells = lines_of(std::regex_replace(l, std::regex("\t"), "\n"));
                 cells[2] = "1";
                 return join(cells, "\t");
             });
         }},
        {"NumFrames too large", Expect::Refused,
         [=](const std::string& t) {
             return header_line(t, 2, [](const std::string& l) {
                 auto cells = lines_of(std::regex_replace(l, std::regex("\t"), "\n"));
                 cells[2] = std::to_string(std::stoi(cells[2]) + 3);
                 return join(cells, "\t");
             });
         }},
        {"a comment line in the rows", Expect::Refused,
         [=](const std::string& t) {
             auto lines = lines_of(t);
             lines.insert(lines.begin() + data_from(t) + 1, "# exported by hand");
             return join(lines);
         }},
        {"a word in a cell", Expect::Refused,
         [=](const std::string& t) { auto lines = lines_of(t); lines.back() = std::regex_replace(lines.back(), std::regex("\t[-0-9.]+"), "\tfast", std::regex_constants::format_first_only); lines.back() = std::regex_replace(lines.back(), std::regex("\t[-0-9.]+"), "\tfast", std::regex_constants::format_first_only); return join(lines); }},
        {"last row cut short", Expect::Refused,
         [](const std::string& t) { const std::string s = rtrim(t); return s.substr(0, s.rfind('\t')); }},
    };
    return v;
}

void run_trc(const std::string& source, const std::string& clean_text) {
    std::vector<std::string> clean_notes;
    const MarkerSequence clean = parse_trc(clean_text, "clean.trc", &clean_notes);
    for (const Variant& v : trc_variants())
        judge<MarkerSequence>(source, v, clean, v.make(clean_text),
                              [](const std::string& t, std::vector<std::string>& notes) { return parse_trc(t, "variant.trc", &notes); },
                              same_markers, table()["TRC"]);
}

// ---- CSV ------------------------------------------------------------------------------------

std::vector<Variant> csv_variants() {
    const auto header_at = [](const std::string& t) {
        const auto lines = lines_of(t);
        std::size_t i = 0;
        while (i < lines.size() && (lines[i].empty() || lines[i][0] == '#')) ++i;
        return i;
    };
    return {
        {"crlf", Expect::Same, [](const std::string& t) { return join(lines_of(t), "\r\n"); }},
        {"bom", Expect::Same, [](const std::string& t) { return "\xEF\xBB\xBF" + t; }},
        {"trailing commas", Expect::Same, [](const std::string& t) { return map_lines(t, 0, [](const std::string& l) { return l.empty() || l[0] == '#' ? l : l + ",,"; }); }},
        {"cells padded with spaces", Expect::Same, [](const std::string& t) { return map_lines(t, 0, [](const std::string& l) { return l.empty() || l[0] == '#' ? l : std::regex_replace(l, std::regex(","), "  ,\t "); }); }},
        {"comments and blank lines between rows", Expect::Same,
         [=](const std::string& t) { return map_lines(t, header_at(t) + 1, [](const std::string& l) { return l + "\n# note\n\n"; }); }},
        {"numbers with exponents", Expect::Same,
         [=](const std::string& t) { return map_lines(t, header_at(t) + 1, [](const std::string& l) { return map_numbers(l, with_exponent); }); }},
        {"zeros written -0", Expect::Same,
         [=](const std::string& t) { return map_lines(t, header_at(t) + 1, [](const std::string& l) { return map_numbers(l, negative_zero); }); }},
        {"blank cells written nan", Expect::Same,
         [=](const std::string& t) {
             return map_lines(t, header_at(t) + 1, [](const std::string& l) {
                 std::string out = std::regex_replace(l, std::regex(",(?=,)"), ",nan");
                 return std::regex_replace(out, std::regex(",$"), ",nan");
             });
         }},
        {"a value in an extra column", Expect::Refused,
         [=](const std::string& t) { return map_lines(t, header_at(t) + 1, [](const std::string& l) { return l + ",7"; }); }},
        {"a row one cell short", Expect::Refused,
         [](const std::string& t) { auto lines = lines_of(t); lines.back() = lines.back().substr(0, lines.back().rfind(',')); return join(lines); }},
        {"a word in a cell", Expect::Refused,
         [](const std::string& t) { auto lines = lines_of(t); lines.back() = std::regex_replace(lines.back(), std::regex(",[-0-9.]+,"), ",fast,", std::regex_constants::format_first_only); return join(lines); }},
        {"header column misnamed", Expect::Refused,
         [=](const std::string& t) { auto lines = lines_of(t); lines[header_at(t)] = std::regex_replace(lines[header_at(t)], std::regex("_y,"), "_q,", std::regex_constants::format_first_only); return join(lines); }},
    };
}

void run_csv(const std::string& source, const std::string& clean_text) {
    const MarkerSequence clean = parse_markers_csv(clean_text, "clean.csv");
    for (const Variant& v : csv_variants())
        judge<MarkerSequence>(source, v, clean, v.make(clean_text),
                              [](const std::string& t, std::vector<std::string>& notes) { return parse_markers_csv(t, "variant.csv", &notes); },
                              same_markers, table()["CSV"]);
}

// ---- BVH ------------------------------------------------------------------------------------

std::vector<Variant> bvh_variants() {
    const auto motion_at = [](const std::string& t) {
        const auto lines = lines_of(t);
        std::size_t i = 0;
        while (i < lines.size() && lines[i].find("Frame Time") == std::string::npos) ++i;
        return i + 1;
    };
    return {
        {"crlf", Expect::Same, [](const std::string& t) { return join(lines_of(t), "\r\n"); }},
        {"bom", Expect::Same, [](const std::string& t) { return "\xEF\xBB\xBF" + t; }},
        {"tabs for spaces", Expect::Same, [](const std::string& t) { return std::regex_replace(t, std::regex(" "), "\t"); }},
        {"runs of spaces and trailing whitespace", Expect::Same,
         [](const std::string& t) { return map_lines(t, 0, [](const std::string& l) { return "   " + std::regex_replace(l, std::regex("[ \t]+"), "  \t  ") + " \t "; }); }},
        {"blank lines", Expect::Same, [](const std::string& t) { return map_lines(t, 0, [](const std::string& l) { return l + "\n"; }); }},
        {"numbers with exponents", Expect::Same,
         [=](const std::string& t) { return map_lines(t, motion_at(t), [](const std::string& l) { return map_numbers(l, with_exponent); }); }},
        {"zeros written -0", Expect::Same,
         [=](const std::string& t) { return map_lines(t, motion_at(t), [](const std::string& l) { return map_numbers(l, negative_zero); }); }},
        {"a value too many", Expect::Refused, [](const std::string& t) { auto lines = lines_of(t); lines.back() += " 0"; return join(lines); }},
        {"a value too few", Expect::Refused, [](const std::string& t) { auto lines = lines_of(t); lines.back() = rtrim(lines.back()); lines.back() = lines.back().substr(0, lines.back().find_last_of(" \t")); return join(lines); }},
        {"a NaN value", Expect::Refused, [](const std::string& t) { auto lines = lines_of(t); lines.back() = "nan" + lines.back().substr(lines.back().find_first_of(" \t")); return join(lines); }},
        {"Frames: one too many", Expect::Refused,
         [](const std::string& t) {
             std::smatch m;
             std::regex_search(t, m, std::regex(R"(Frames:\s*([0-9]+))"));
             return m.prefix().str() + "Frames: " + std::to_string(std::stoi(m.str(1)) + 1) + m.suffix().str();
         }},
        {"Frames: one too few", Expect::Refused,
         [](const std::string& t) {
             std::smatch m;
             std::regex_search(t, m, std::regex(R"(Frames:\s*([0-9]+))"));
             return m.prefix().str() + "Frames: " + std::to_string(std::stoi(m.str(1)) - 1) + m.suffix().str();
         }},
        {"a comment line", Expect::Refused, [](const std::string& t) { auto lines = lines_of(t); lines.insert(lines.begin() + 3, "# exported by hand"); return join(lines); }},
    };
}

void run_bvh(const std::string& source, const std::string& clean_text) {
    const Clip clean = parse_bvh(clean_text, "clean.bvh");
    for (const Variant& v : bvh_variants())
        judge<Clip>(source, v, clean, v.make(clean_text),
                    [](const std::string& t, std::vector<std::string>&) { return parse_bvh(t, "variant.bvh"); }, same_clip,
                    table()["BVH"]);
}

// A small BVH text: two joints, a few frames of made-up motion.
std::string generated_bvh(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(-90, 90);
    std::string t = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                    "  JOINT Knee\n  {\n    OFFSET 0 -0.45 0.0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
                    "    End Site\n    {\n      OFFSET 0 -0.4 0\n    }\n  }\n}\nMOTION\nFrames: 6\nFrame Time: 0.0333333\n";
    for (int f = 0; f < 6; ++f) {
        char row[256];
        std::snprintf(row, sizeof row, "%.4f 0.9 0 %.3f %.3f 0 %.4f %.4f %.5f\n", 0.01 * f, angle(rng), angle(rng), angle(rng), angle(rng), angle(rng));
        t += row;
    }
    return t;
}

}  // namespace

TEST(TextVariants, TrcVariantsReadTheSameOrAreRefusedWithTheLine) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const MarkerSequence take = generated_take(3 + static_cast<int>(seed), 5 + 2 * static_cast<int>(seed), seed);
        run_trc("generated " + std::to_string(seed),
                written([&](const std::filesystem::path& p) { write_trc(take, p); }, "g" + std::to_string(seed) + ".trc"));
    }
    if (const auto data = test::shared_data_dir())
        for (const char* f : {"trc/subject01_walk1.trc", "trc/motek_T_pose_cmu41.trc"})
            if (std::filesystem::exists(*data / f)) run_trc(f, read_file(*data / f));
    print_row("TRC");
}

TEST(TextVariants, CsvVariantsReadTheSameOrAreRefusedWithTheLine) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const MarkerSequence take = generated_take(2 + static_cast<int>(seed), 4 + static_cast<int>(seed), 10 + seed);
        run_csv("generated " + std::to_string(seed),
                written([&](const std::filesystem::path& p) { write_markers_csv(take, p); }, "g" + std::to_string(seed) + ".csv"));
    }
    print_row("CSV");
}

TEST(TextVariants, BvhVariantsReadTheSameOrAreRefusedWithTheLine) {
    for (unsigned seed : {1u, 2u}) run_bvh("generated " + std::to_string(seed), generated_bvh(seed));
    if (const auto data = test::shared_data_dir())
        for (const char* f : {"bvh/bandai_dataset-1_bow_normal_001.bvh"})
            if (std::filesystem::exists(*data / f)) run_bvh(f, read_file(*data / f));
    print_row("BVH");
}
