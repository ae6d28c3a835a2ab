#include "huecap/io/csv.hpp"

#include <climits>
#include <cmath>
#include <optional>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/units.hpp"
#include "marker_rows.hpp"
#include "text_scan.hpp"

namespace huecap {

using namespace io_detail;

namespace {

// "# key=value" before the header.
void parse_setting(std::string_view comment, long line_no, const std::string& file,
                   std::optional<double>& rate, double& metres, std::string& units) {
    comment = trim(comment.substr(1));
    const std::size_t eq = comment.find('=');
    if (eq == std::string_view::npos) return;  // plain comment
    const std::string_view key = trim(comment.substr(0, eq));
    const std::string_view value = trim(comment.substr(eq + 1));
    if (equals_nocase(key, "rate")) {
        double r;
        if (!parse_double(value, r) || !(r > 0) || !std::isfinite(r))
            throw ParseError(file, at_line(line_no), "expected '# rate=' a positive number, found " + excerpt(value));
        rate = r;
    } else if (equals_nocase(key, "units")) {
        const std::string_view name = canonical_unit_name(value);
        if (name != "m" && name != "cm" && name != "mm")
            throw ParseError(file, at_line(line_no), "expected '# units=' m, cm or mm, found " + excerpt(value));
        metres = *metres_per_unit(name);
        units = std::string(name);
    }
}

// "NAME_x" -> NAME and axis 0..2, or false.
bool split_column(std::string_view column, std::string_view& name, int& axis) {
    const std::size_t us = column.rfind('_');
    if (us == std::string_view::npos || us == 0 || us + 2 != column.size()) return false;
    const char a = static_cast<char>(column[us + 1] | 0x20);
    if (a < 'x' || a > 'z') return false;
    name = column.substr(0, us);
    axis = a - 'x';
    return true;
}

}  // namespace

MarkerSequence parse_markers_csv(std::string_view text, const std::string& file,
                                 std::vector<std::string>* warnings) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    LineCursor lines(text);
    std::string_view line;
    std::vector<std::string_view> cells;
    std::optional<double> rate;
    double metres = 1.0;
    std::string units = "m";

    // Settings, then the header.
    long header_line = 0;
    while (lines.next(line)) {
        const std::string_view t = trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            parse_setting(t, lines.line_number(), file, rate, metres, units);
            continue;
        }
        header_line = lines.line_number();
        break;
    }
    if (!header_line)
        throw ParseError(file, at_line(lines.line_number()), "file ends; expected the header 'frame,time,NAME_x,NAME_y,NAME_z,...'");
    split_on(line, ',', cells);
    drop_trailing_empty_cells(cells);  // "frame,time,A_x,A_y,A_z," (a trailing comma)
    if (cells.size() < 2 || !equals_nocase(cells[0], "frame") || !equals_nocase(cells[1], "time"))
        throw ParseError(file, at_line(header_line),
                         "expected the header to start with 'frame,time', found " + excerpt(trim(line)));
    if ((cells.size() - 2) % 3 != 0 || cells.size() == 2)
        throw ParseError(file, at_line(header_line),
                         "expected 'frame,time' and three columns (NAME_x,NAME_y,NAME_z) per marker, found " +
                             std::to_string(cells.size()) + " columns");
    MarkerSequence seq;
    for (std::size_t c = 2; c < cells.size(); c += 3) {
        std::string_view name;
        for (int k = 0; k < 3; ++k) {
            std::string_view n;
            int axis;
            if (!split_column(cells[c + k], n, axis) || axis != k || (k > 0 && n != name))
                throw ParseError(file, at_line(header_line),
                                 "column " + std::to_string(c + k + 1) + ": expected " +
                                     (k == 0 ? std::string("NAME_x") : std::string(name) + "_" + "xyz"[k]) +
                                     ", found " + excerpt(cells[c + k]));
            name = n;
        }
        seq.names.emplace_back(name);
    }
    make_names_unique(seq.names, [&](const std::string& t) {
        if (warnings) warnings->push_back(file + ": " + t);
    });
    seq.source_format = "csv";
    seq.source_units = units;
    seq.source_up_axis = "Y";

    const std::size_t columns = cells.size();
    const int markers = seq.marker_count();
    seq.positions.reserve(std::min<std::size_t>(text.size() / (columns + 1) + 1, 1u << 20) * markers);
    std::vector<double> times;
    while (lines.next(line)) {
        const std::string_view t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const long ln = lines.line_number();
        split_on(line, ',', cells);
        drop_trailing_empty_cells(cells, columns);
        if (cells.size() != columns)
            throw ParseError(file, at_line(ln),
                             "expected " + std::to_string(columns) + " cells as in the header, found " +
                                 std::to_string(cells.size()) + (lines.last_line_terminated() ? "" : " (truncated?)"));
        long frame;
        if (!parse_frame_number(cells[0], frame))
            throw ParseError(file, at_line(ln), "expected a frame number in column 1, found " + excerpt(cells[0]));
        if (times.empty()) seq.first_frame = static_cast<int>(frame);
        double time = std::nan("");
        if (!cells[1].empty() && !parse_double(cells[1], time))
            throw ParseError(file, at_line(ln), "expected a time in seconds in column 2, found " + excerpt(cells[1]));
        times.push_back(time);
        append_xyz_cells(cells, 2, markers, metres, seq.positions, [&](std::size_t c, std::string_view cell) {
            return ParseError(file, at_line(ln),
                              "column " + std::to_string(c + 1) + " (" + seq.names[(c - 2) / 3] + "_" +
                                  "xyz"[(c - 2) % 3] + "): expected a number (within float range) or an empty cell, found " + excerpt(cell));
        });
    }
    if (rate) seq.rate = *rate;
    else if (const auto r = rate_from_times(times)) seq.rate = *r;
    else
        throw ParseError(file, at_line(header_line),
                         "no '# rate=' line and no time column to derive the frame rate from (" +
                             std::to_string(times.size()) + " rows)");
    return seq;
}

MarkerSequence read_markers_csv(const std::filesystem::path& path, std::vector<std::string>* warnings) {
    return parse_markers_csv(read_file(path), path.string(), warnings);
}

}  // namespace huecap
