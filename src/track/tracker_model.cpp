#include "huecap/track/tracker_model.hpp"

#include <cmath>
#include <set>

#include "huecap/error.hpp"

namespace huecap {

bool TrackerMarker::on_midline() const { return std::abs(rest_position.x()) < 0.05; }

void TrackerModel::validate() const {
    if (markers.empty()) throw Error("tracker model: no markers");
    std::set<std::string> names;
    for (const TrackerMarker& m : markers) {
        if (m.name.empty()) throw Error("tracker model: a marker has no name");
        if (!names.insert(m.name).second) throw Error("tracker model: marker '" + m.name + "' appears twice");
        if (m.colour_class < 0) throw Error("tracker model: marker '" + m.name + "' has no colour class");
        if (!m.rest_position.allFinite()) throw Error("tracker model: marker '" + m.name + "' has no rest position");
    }
    const int n = static_cast<int>(markers.size());
    for (int m = 0; m < n; ++m) {
        int steps = 0;
        for (int p = markers[static_cast<std::size_t>(m)].parent; p != -1; p = markers[static_cast<std::size_t>(p)].parent) {
            if (p < 0 || p >= n)
                throw Error("tracker model: marker '" + markers[static_cast<std::size_t>(m)].name + "' has parent " +
                            std::to_string(p) + ", not a marker index");
            if (p == m || ++steps > n)
                throw Error("tracker model: marker '" + markers[static_cast<std::size_t>(m)].name + "' is its own ancestor");
        }
    }
}

}  // namespace huecap
