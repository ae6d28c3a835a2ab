#pragma once
// TRC marker files (OpenSim, Motion Analysis, Motek, BTK/Mokka and others).
//
// What is read:
//   line 1  "PathFileType 4 (X/Y/Z) name"      (only the leading keyword is checked)
//   line 2  header keys  (DataRate CameraRate NumFrames NumMarkers Units OrigDataRate ...)
//   line 3  header values, matched to the keys by position
//   line 4  "Frame# Time NAME1 [ ] [ ] NAME2 ..."  marker names (empty cells between them skipped)
//   line 5  "X1 Y1 Z1 X2 ..."  coordinate labels (optional)
//   then one row per frame: frame number, time, x y z per marker; blank lines are skipped.
// Cells are tab-separated when the line holds a tab (then an empty cell is a missing value),
// otherwise separated by runs of spaces. LF or CRLF line ends, a UTF-8 byte order mark is skipped.
//
// Conventions: a marker with any empty or NaN coordinate is missing (NaN in all three); a row
// that stops early leaves its trailing markers missing. `Units` must be mm, cm or m (refused
// otherwise) and positions are converted to metres; TRC is Y-up, as huecap, so axes are kept.
// The rate is DataRate (else CameraRate, else derived from the Time column); the first frame is
// the first row's frame number.
//
// When the header disagrees with itself, the marker names and data columns are trusted over
// NumMarkers (a note is added to `warnings`); rows beyond NumFrames are kept (also noted).
// Fewer rows than NumFrames is an error: the file was cut short.
//
// Errors: ParseError naming the file, the line and what was expected.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "huecap/marker_sequence.hpp"

namespace huecap {

MarkerSequence read_trc(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);
// The same from text already in memory; `file_name` is used in messages.
MarkerSequence parse_trc(std::string_view text, const std::string& file_name,
                         std::vector<std::string>* warnings = nullptr);

}  // namespace huecap
