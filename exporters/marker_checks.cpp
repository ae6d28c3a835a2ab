#include "marker_checks.hpp"

#include <cmath>

#include "huecap/error.hpp"

namespace huecap::export_detail {

void check_markers(const MarkerSequence& markers, const std::string& forbidden, const std::string& forbidden_what) {
    if (markers.names.empty()) throw Error("no markers to write");
    if (markers.positions.size() % markers.names.size() != 0)
        throw Error("marker positions (" + std::to_string(markers.positions.size()) + ") are not a whole number of frames of " +
                    std::to_string(markers.names.size()) + " markers");
    if (!(markers.rate > 0) || !std::isfinite(markers.rate)) throw Error("markers have no positive frame rate");
    for (const std::string& name : markers.names) {
        if (name.empty()) throw Error("a marker has an empty name");
        if (name.find_first_of(forbidden) != std::string::npos)
            throw Error("marker name '" + name + "' holds " + forbidden_what + ", which this format cannot store");
    }
}

}  // namespace huecap::export_detail
