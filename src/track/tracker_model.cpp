#include "huecap/track/tracker_model.hpp"

#include <set>

#include "huecap/error.hpp"

namespace huecap {

void TrackerModel::validate() const {
    if (markers.empty()) throw Error("tracker model: no markers");
    std::set<std::string> names;
    for (const TrackerMarker& m : markers) {
        if (m.name.empty()) throw Error("tracker model: a marker has no name");
        if (!names.insert(m.name).second) throw Error("tracker model: marker '" + m.name + "' appears twice");
        if (m.colour_class < 0) throw Error("tracker model: marker '" + m.name + "' has no colour class");
        if (!m.rest_position.allFinite()) throw Error("tracker model: marker '" + m.name + "' has no rest position");
    }
}

}  // namespace huecap
