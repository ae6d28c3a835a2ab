#pragma once
// Pieces the row-per-frame marker readers (TRC, CSV) share: x, y, z cells to positions with
// missing samples as NaN, repeated marker names, and a frame rate from a time column.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "huecap/error.hpp"
#include "huecap/marker_sequence.hpp"
#include "text_scan.hpp"

namespace huecap::io_detail {

// Appends `markers` positions read from cells[first], cells[first+1], ... (x, y, z each),
// scaled by `metres_per_unit`. A marker with an empty, absent or NaN coordinate is missing.
// A cell that is not a number, or whose metres a float cannot hold (inf, 1e39), throws
// make_error(column index, cell).
template <class MakeError>
void append_xyz_cells(const std::vector<std::string_view>& cells, std::size_t first, int markers,
                      double metres_per_unit, std::vector<Eigen::Vector3f>& positions,
                      const MakeError& make_error) {
    for (int m = 0; m < markers; ++m) {
        const std::size_t c = first + 3 * static_cast<std::size_t>(m);
        double xyz[3];
        bool missing = false;
        for (int k = 0; k < 3; ++k) {
            const std::size_t col = c + static_cast<std::size_t>(k);
            if (col >= cells.size() || cells[col].empty()) {
                missing = true;
                continue;
            }
            if (!parse_double(cells[col], xyz[k])) throw make_error(col, cells[col]);
            xyz[k] *= metres_per_unit;
            // Positions are floats: a value beyond their range would become infinite.
            if (std::fabs(xyz[k]) > std::numeric_limits<float>::max()) throw make_error(col, cells[col]);
            if (std::isnan(xyz[k])) missing = true;
        }
        positions.push_back(missing ? missing_position()
                                    : Eigen::Vector3f(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                                                      static_cast<float>(xyz[2])));
    }
}

// Renames repeats ("LKNE", "LKNE" -> "LKNE", "LKNE_2") so markers can be found by name; each
// rename is reported through `note`.
void make_names_unique(std::vector<std::string>& names, const std::function<void(const std::string&)>& note);

// A frame number cell: an integer, or a number with nothing after the point ("12.0", as some
// spreadsheets write them), within int range. False otherwise.
bool parse_frame_number(std::string_view cell, long& frame);

// Drops empty cells at the end of a row beyond `keep` cells (trailing separators).
void drop_trailing_empty_cells(std::vector<std::string_view>& cells, std::size_t keep = 0);

// Frames per second from per-row times (NaN where a row has none): (rows apart) / (seconds
// apart) between the first and last timed rows, snapped to a whole number when within 0.05%
// (times printed with three decimals make 30 Hz look like 30.003 Hz). nullopt when fewer than
// two rows are timed, the times do not increase, or they give no finite positive rate.
std::optional<double> rate_from_times(const std::vector<double>& times);

}  // namespace huecap::io_detail
