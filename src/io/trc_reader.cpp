#include "huecap/io/trc.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <optional>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/units.hpp"
#include "text_scan.hpp"
#include "marker_rows.hpp"

namespace huecap {

using namespace io_detail;

namespace {

struct TrcHeader {
    std::optional<double> data_rate;
    std::optional<double> camera_rate;
    std::optional<long> num_frames;
    std::optional<long> num_markers;
    std::string units;
};

void note(std::vector<std::string>* warnings, const std::string& file, const std::string& text) {
    if (warnings) warnings->push_back(file + ": " + text);
}

// Lines 2 and 3: keys and their values, matched by position.
TrcHeader parse_header(const std::vector<std::string_view>& keys,
                       const std::vector<std::string_view>& values, const std::string& file,
                       long values_line) {
    TrcHeader h;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const std::string_view key = keys[i];
        if (key.empty()) continue;
        const std::string_view value = i < values.size() ? values[i] : std::string_view{};
        auto number = [&](std::optional<double>& out) {
            double v;
            if (value.empty()) return;
            if (!parse_double(value, v) || !std::isfinite(v))
                throw ParseError(file, at_line(values_line),
                                 "expected a number for " + std::string(key) + ", found " + excerpt(value));
            out = v;
        };
        auto count = [&](std::optional<long>& out) {
            long v;
            if (value.empty()) return;
            if (!parse_long(value, v) || v < 0)
                throw ParseError(file, at_line(values_line),
                                 "expected a count for " + std::string(key) + ", found " + excerpt(value));
            out = v;
        };
        if (equals_nocase(key, "DataRate")) number(h.data_rate);
        else if (equals_nocase(key, "CameraRate")) number(h.camera_rate);
        else if (equals_nocase(key, "NumFrames")) count(h.num_frames);
        else if (equals_nocase(key, "NumMarkers")) count(h.num_markers);
        else if (equals_nocase(key, "Units")) h.units = std::string(value);
    }
    return h;
}

// Header values matched to `keys` keys: writers pad them with spaces and separate them by one
// tab or several, so a whitespace split is taken when it gives one value per key, or when the
// tab cells outnumber the keys; otherwise the tab cells, where an empty cell is a value left out
// ("\t\t2\t1\tmm": no DataRate, no CameraRate).
void split_header_values(std::string_view line, std::size_t keys, std::vector<std::string_view>& cells) {
    split_whitespace(line, cells);
    if (cells.size() == keys || line.find('\t') == std::string_view::npos) return;
    std::vector<std::string_view> tab_cells;
    split_on(line, '\t', tab_cells);
    while (!tab_cells.empty() && tab_cells.back().empty()) tab_cells.pop_back();
    if (tab_cells.size() <= keys) cells = std::move(tab_cells);
}

// How many markers the data rows hold values for: (last column with a value - Frame#, Time) / 3,
// rounded up, over every row from `first_row` on. Reads ahead on a copy of the cursor.
long data_marker_count(LineCursor lines, std::string_view first_row) {
    std::vector<std::string_view> cells;
    std::size_t last = 0;  // 1 + index of the last column holding a value
    auto scan = [&](std::string_view row) {
        split_tabs_or_spaces(row, cells);
        for (std::size_t c = cells.size(); c > last; --c)
            if (!cells[c - 1].empty()) {
                last = c;
                break;
            }
    };
    if (!first_row.empty()) scan(first_row);
    std::string_view line;
    while (lines.next(line))
        if (!is_blank(line)) scan(line);
    return last > 2 ? static_cast<long>((last - 2 + 2) / 3) : 0;
}

bool next_line(LineCursor& lines, std::string_view& line, const std::string& file, const char* expected) {
    if (!lines.next(line))
        throw ParseError(file, at_line(lines.line_number() + 1), std::string("file ends; expected ") + expected);
    return true;
}

}  // namespace

MarkerSequence parse_trc(std::string_view text, const std::string& file,
                         std::vector<std::string>* warnings) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    LineCursor lines(text);
    std::string_view line;
    std::vector<std::string_view> cells, keys;

    next_line(lines, line, file, "the 'PathFileType' line");
    if (!starts_with_nocase(trim(line), "PathFileType"))
        throw ParseError(file, at_line(1),
                         "expected a TRC file starting with 'PathFileType', found " + excerpt(trim(line)));

    // The keys split on any run of whitespace; the values too unless one tab per key with
    // empty cells lines up with the keys better (see split_header_values).
    next_line(lines, line, file, "the header keys (DataRate CameraRate NumFrames NumMarkers Units ...)");
    split_whitespace(line, keys);
    if (std::none_of(keys.begin(), keys.end(), [](std::string_view k) { return equals_nocase(k, "Units"); }))
        throw ParseError(file, at_line(2),
                         "expected the header keys (DataRate CameraRate NumFrames NumMarkers Units ...), found " +
                             excerpt(trim(line)));
    next_line(lines, line, file, "the header values");
    split_header_values(line, keys.size(), cells);
    const TrcHeader header = parse_header(keys, cells, file, 3);

    const std::string_view unit_name = canonical_unit_name(header.units);
    const std::optional<double> unit = metres_per_unit(unit_name);
    if (unit_name != "mm" && unit_name != "cm" && unit_name != "m")
        throw ParseError(file, at_line(3), "expected Units mm, cm or m, found " + excerpt(header.units));

    // Line 4: marker names after "Frame#" and "Time".
    next_line(lines, line, file, "the marker names line (Frame# Time NAME ...)");
    const long names_line = lines.line_number();
    split_tabs_or_spaces(line, cells);
    if (cells.size() < 2 || !starts_with_nocase(cells[0], "Frame"))
        throw ParseError(file, at_line(names_line),
                         "expected the marker names line starting with 'Frame#', found " + excerpt(trim(line)));
    std::vector<std::string> names;
    for (std::size_t i = 2; i < cells.size(); ++i)
        if (!cells[i].empty()) names.emplace_back(cells[i]);

    // Line 5 (optional): X1 Y1 Z1 ... ; its count tells how many markers the columns hold.
    std::string_view first_data;
    long first_data_line = 0;
    while (lines.next(line)) {
        if (is_blank(line)) continue;
        split_tabs_or_spaces(line, cells);
        const auto first = std::find_if(cells.begin(), cells.end(), [](std::string_view c) { return !c.empty(); });
        double dummy;
        if (first != cells.end() && !parse_double(*first, dummy) && (first_data_line == 0) &&
            lines.line_number() == names_line + 1) {
            const long labels = std::count_if(cells.begin(), cells.end(), [](std::string_view c) { return !c.empty(); });
            const long column_markers = labels / 3;
            if (column_markers > static_cast<long>(names.size())) {
                note(warnings, file,
                     "line " + std::to_string(lines.line_number()) + " labels " + std::to_string(column_markers) +
                         " markers but line " + std::to_string(names_line) + " names " +
                         std::to_string(names.size()) + "; the unnamed ones are called unnamed_<n>");
                for (long m = static_cast<long>(names.size()); m < column_markers; ++m)
                    names.push_back("unnamed_" + std::to_string(m + 1));
            }
            continue;
        }
        first_data = line;
        first_data_line = lines.line_number();
        break;
    }
    // Markers the data rows hold values for: a names line shorter than the data (an EVaRT export
    // names 33 markers, says NumMarkers 66 and fills columns for 66) loses no data.
    const long data_markers = data_marker_count(lines, first_data);
    if (data_markers > static_cast<long>(names.size())) {
        note(warnings, file,
             "the rows hold values for " + std::to_string(data_markers) + " markers but line " +
                 std::to_string(names_line) + " names " + std::to_string(names.size()) +
                 "; the unnamed ones are called unnamed_<n>");
        for (long m = static_cast<long>(names.size()); m < data_markers; ++m)
            names.push_back("unnamed_" + std::to_string(m + 1));
    }
    if (names.empty())
        throw ParseError(file, at_line(names_line), "expected at least one marker name after 'Frame#' and 'Time'");
    make_names_unique(names, [&](const std::string& text) { note(warnings, file, text); });

    const int markers = static_cast<int>(names.size());
    if (header.num_markers && *header.num_markers != markers)
        note(warnings, file,
             "header says NumMarkers " + std::to_string(*header.num_markers) + " but the names line and the rows hold " +
                 std::to_string(markers) + " markers; using " + std::to_string(markers));

    MarkerSequence seq;
    seq.names = std::move(names);
    seq.source_format = "trc";
    seq.source_units = std::string(unit_name);
    seq.source_up_axis = "Y";

    // Data rows.
    const std::size_t columns = 2 + 3 * static_cast<std::size_t>(markers);
    if (header.num_frames) {
        // Never trust a count beyond what the bytes could hold.
        const std::size_t cap = text.size() / (columns + 1) + 1;
        seq.positions.reserve(std::min<std::size_t>(static_cast<std::size_t>(*header.num_frames), cap) * markers);
    }
    std::vector<double> times;
    long previous_frame = 0;
    bool gap_noted = false, frame_blank_noted = false;
    int rows = 0;
    auto take_row = [&](std::string_view row, long line_no, bool terminated) {
        split_tabs_or_spaces(row, cells);
        long frame_number = previous_frame + 1;
        if (cells[0].empty()) {
            if (!frame_blank_noted)
                note(warnings, file,
                     "line " + std::to_string(line_no) + ": no frame number in column 1; taken as the next frame");
            frame_blank_noted = true;
        } else if (!parse_frame_number(cells[0], frame_number)) {
            throw ParseError(file, at_line(line_no), "expected a frame number in column 1, found " + excerpt(cells[0]));
        }
        // Columns beyond the markers hold no values (data_marker_count made room for all).
        if (cells.size() < columns && !terminated) {
            throw ParseError(file, at_line(line_no),
                             "the file ends inside this row after " + std::to_string(cells.size()) + " of " +
                                 std::to_string(columns) + " columns (truncated?)");
        }
        double t = std::nan("");
        if (cells.size() > 1 && !cells[1].empty() && !parse_double(cells[1], t))
            throw ParseError(file, at_line(line_no), "expected a time in column 2, found " + excerpt(cells[1]));
        times.push_back(t);
        if (rows == 0) seq.first_frame = static_cast<int>(frame_number);
        else if (frame_number != previous_frame + 1 && !gap_noted) {
            note(warnings, file,
                 "line " + std::to_string(line_no) + ": frame " + std::to_string(frame_number) + " follows frame " +
                     std::to_string(previous_frame) + "; rows are taken as consecutive frames");
            gap_noted = true;
        }
        previous_frame = frame_number;
        append_xyz_cells(cells, 2, markers, *unit, seq.positions,
                         [&](std::size_t c, std::string_view cell) {
                             return ParseError(file, at_line(line_no),
                                               "column " + std::to_string(c + 1) + " (" + seq.names[(c - 2) / 3] +
                                                   " " + "XYZ"[(c - 2) % 3] +
                                                   "): expected a number (within float range) or an empty cell, found " + excerpt(cell));
                         });
        ++rows;
    };
    if (first_data_line) take_row(first_data, first_data_line, lines.last_line_terminated());
    while (lines.next(line)) {
        if (is_blank(line)) continue;
        take_row(line, lines.line_number(), lines.last_line_terminated());
    }

    if (header.num_frames && rows < *header.num_frames)
        throw ParseError(file, at_line(lines.line_number()),
                         "header says NumFrames " + std::to_string(*header.num_frames) + " but the file ends after " +
                             std::to_string(rows) + " rows (truncated?)");
    if (header.num_frames && rows > *header.num_frames)
        note(warnings, file,
             "header says NumFrames " + std::to_string(*header.num_frames) + " but the file holds " +
                 std::to_string(rows) + " rows; all are kept");

    const std::optional<double> time_rate = rate_from_times(times);
    if (header.data_rate && *header.data_rate > 0) seq.rate = *header.data_rate;
    else if (header.camera_rate && *header.camera_rate > 0) seq.rate = *header.camera_rate;
    else if (const auto r = time_rate) {
        seq.rate = *r;
        note(warnings, file, "no usable DataRate; " + std::to_string(seq.rate) + " Hz derived from the Time column");
    } else
        throw ParseError(file, at_line(3), "expected a positive DataRate (or a Time column to derive it from)");
    // The Time column is checked, not trusted: the header's rate wins, but a disagreement is said.
    if (time_rate && std::abs(*time_rate - seq.rate) > 0.01 * seq.rate)
        note(warnings, file,
             "the Time column steps at " + std::to_string(*time_rate) + " Hz but the header says " +
                 std::to_string(seq.rate) + " Hz; using the header's rate");
    return seq;
}

MarkerSequence read_trc(const std::filesystem::path& path, std::vector<std::string>* warnings) {
    return parse_trc(read_file(path), path.string(), warnings);
}

}  // namespace huecap
