#include "huecap/capture/label_report.hpp"

#include <nlohmann/json.hpp>

#include "huecap/atomic_file.hpp"
#include "huecap/solve/marker_set.hpp"

namespace huecap {

std::string label_report_json(const CaptureResult& result, double rate) {
    const CaptureStats& st = result.stats;
    int trajectories = 0;
    for (const std::string& name : result.markers.names) trajectories += is_unlabelled(name);
    nlohmann::ordered_json j;
    j["format"] = "huecap-label-report";
    j["version"] = 1;
    j["frames"] = st.frames;
    j["rate"] = rate;
    j["points"] = st.points;
    j["labelled"] = st.labelled;
    j["unlabelled_points"] = st.unlabelled;
    j["unlabelled_trajectories"] = trajectories;
    nlohmann::ordered_json markers = nlohmann::ordered_json::array();
    for (const MarkerCaptureReport& m : result.report) {
        nlohmann::ordered_json e;
        e["name"] = m.name;
        e["labelled"] = m.found;
        e["unlabelled"] = m.missing;
        e["gaps"] = m.gaps;
        e["longest_gap"] = m.longest_gap;
        e["swaps_repaired"] = m.swaps_repaired;
        markers.push_back(e);
    }
    j["markers"] = markers;
    return j.dump(2) + "\n";
}

void write_label_report(const CaptureResult& result, double rate, const std::filesystem::path& file) {
    write_file_atomically(file, label_report_json(result, rate));
}

}  // namespace huecap
