#pragma once
// Which stored points a C3D read keeps, and under which names.
#include <cstddef>
#include <string>
#include <vector>

#include "huecap/io/c3d.hpp"

namespace huecap::c3d {

struct PointSelection {
    std::vector<std::size_t> points;  // stored point indices, in file order
    std::vector<std::string> names;   // unique
    std::size_t skipped = 0;          // non-marker points left out
    std::vector<std::string> notes;   // names made up, prefixes kept, repeats renamed
};

// `used` is POINT:USED. See c3d.hpp for the rules (labels, prefixes, non-marker points).
PointSelection select_points(const ParameterSection& parameters, std::size_t used,
                             const MarkerReadOptions& options);

}  // namespace huecap::c3d
