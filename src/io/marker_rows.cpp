#include "marker_rows.hpp"

#include <climits>
#include <map>
#include <set>

namespace huecap::io_detail {

void make_names_unique(std::vector<std::string>& names, const std::function<void(const std::string&)>& note) {
    std::set<std::string> seen(names.begin(), names.end());
    if (seen.size() == names.size()) return;
    std::set<std::string> used;
    // Where each name's suffixes go on: 30000 repeats of one name must not retry _2, _3 ... each.
    std::map<std::string, int> next_suffix;
    for (std::string& name : names) {
        if (used.insert(name).second) continue;
        int& k = next_suffix.try_emplace(name, 2).first->second;
        std::string renamed;
        do renamed = name + "_" + std::to_string(k++);
        while (seen.count(renamed) || used.count(renamed));
        note("marker name " + name + " repeats; the repeat is called " + renamed);
        used.insert(renamed);
        name = renamed;
    }
}

bool parse_frame_number(std::string_view cell, long& frame) {
    if (parse_long(cell, frame)) return frame >= INT_MIN && frame <= INT_MAX;
    double v;
    if (!parse_double(cell, v) || v != std::floor(v) || !(std::fabs(v) <= INT_MAX)) return false;
    frame = static_cast<long>(v);
    return true;
}

void drop_trailing_empty_cells(std::vector<std::string_view>& cells, std::size_t keep) {
    while (cells.size() > keep && cells.back().empty()) cells.pop_back();
}

std::optional<double> rate_from_times(const std::vector<double>& times) {
    std::size_t first = times.size(), last = times.size();
    for (std::size_t i = 0; i < times.size(); ++i)
        if (std::isfinite(times[i])) {
            if (first == times.size()) first = i;
            last = i;
        }
    if (first == times.size() || last == first) return std::nullopt;
    const double span = times[last] - times[first];
    if (!(span > 0)) return std::nullopt;
    double rate = static_cast<double>(last - first) / span;
    if (!(std::isfinite(rate) && rate > 0)) return std::nullopt;  // times 1e-320 or 1e308 apart
    const double whole = std::round(rate);
    if (whole > 0 && std::abs(rate - whole) <= 5e-4 * whole) rate = whole;
    return rate;
}

}  // namespace huecap::io_detail
