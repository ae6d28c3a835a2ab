#pragma once
// huecap's plain marker CSV: one row per frame, easy to write from any tool and to read in a
// spreadsheet or with pandas (`pd.read_csv(path, comment='#')`).
//
//   # any comment line starts with '#'
//   # rate=120          optional, frames per second
//   # units=m           optional: m (the default), cm or mm
//   frame,time,LFHD_x,LFHD_y,LFHD_z,RFHD_x,RFHD_y,RFHD_z,...
//   1,0,0.1035,1.6012,0.0211,,,,...
//
// - Comma-separated, no quoting (marker names may hold anything but commas and line breaks);
//   spaces around cells are ignored; LF or CRLF; blank lines and '#' lines are skipped
//   anywhere, but `key=value` comments count only before the header.
// - The header is `frame,time` then three columns per marker named NAME_x, NAME_y, NAME_z, in
//   that order (the suffix is split at the last '_', case-insensitive).
// - Positions in metres unless `# units=` says otherwise; right-handed, Y up (huecap's own
//   convention, nothing is converted).
// - An empty cell (or "nan") is a missing coordinate; a marker with any coordinate missing is
//   missing in all three. Every row has as many cells as the header (trailing empty cells, as
//   a trailing comma makes, are ignored in the header and the rows; a short row is an error).
//   Numbers are read locale-free ("1e3", "-0", "+1.5", ".5").
// - `frame` is an integer (or "12.0"); the first row's value is the first frame, rows are consecutive
//   frames. `time` is in seconds and may be empty.
// - The rate is `# rate=` when given; otherwise it is derived from the time column (rows apart
//   over seconds apart, first to last timed row, snapped to a whole number within 0.05%); a file
//   with neither is refused.
//
// Errors: ParseError naming the file, the line and what was expected.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "huecap/marker_sequence.hpp"

namespace huecap {

MarkerSequence read_markers_csv(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);
MarkerSequence parse_markers_csv(std::string_view text, const std::string& file_name,
                                 std::vector<std::string>* warnings = nullptr);

}  // namespace huecap
