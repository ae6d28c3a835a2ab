#pragma once
// TRC marker files (OpenSim, Motion Analysis, Motek, BTK/Mokka and others).
//
// What is read (as tolerant as OpenSim's and BTK's readers, and documented here):
//   line 1  "PathFileType 4 (X/Y/Z) name"      (only the leading keyword is checked)
//   line 2  header keys  (DataRate CameraRate NumFrames NumMarkers Units OrigDataRate ...)
//   line 3  header values, matched to the keys by position
//   line 4  "Frame# Time NAME1 [ ] [ ] NAME2 ..."  marker names (empty cells between them skipped)
//   line 5  "X1 Y1 Z1 X2 ..."  coordinate labels (optional)
//   then one row per frame: frame number, time, x y z per marker; blank lines are skipped.
// Line 2 splits on any run of spaces and tabs; line 3 too when that gives one value per key or
// the line holds more tab cells than there are keys (values padded with spaces and separated by
// several tabs line up with their keys), otherwise on single tabs, an empty cell being a value
// left out. Lines 4 on are tab-separated when the line holds a tab
// (then an empty cell is a missing value, and trailing tabs add nothing), otherwise separated by
// runs of spaces. LF or CRLF line ends; a UTF-8 byte order mark is skipped.
//
// Conventions: a marker with any empty or NaN coordinate is missing (NaN in all three); a row
// that stops early (before its line end) leaves its trailing markers missing. `Units` must be
// mm, cm or m (refused otherwise) and positions are converted to metres; TRC is Y-up, as huecap,
// so axes are kept. Numbers are read locale-free ("1e3", "-0", "+1.5", ".5", "nan").
//
// Counts, reconciled rather than trusted (each disagreement is a note in `warnings`):
//  - markers: as many as the names line names, the coordinate labels label, or the rows hold
//    values for, whichever is most; markers without a name are called unnamed_<n>. NumMarkers
//    only gives a note when it disagrees.
//  - frames: every row is kept; more rows than NumFrames is a note, fewer is an error (the file
//    was cut short).
//  - Frame#: the first row's number is the first frame; rows are consecutive frames (a jump is a
//    note); an empty Frame# cell is the next frame (a note); "12.0" reads as 12.
//  - rate: DataRate (else CameraRate, else derived from the Time column). A Time column whose
//    steps give a rate more than 1% away from the header's is a note; the header's rate is used.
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
