#pragma once
// The label quality of a captured take, per marker: frames labelled, frames without a label,
// labels the body check repaired, longest gap; and for the take the unlabelled points kept.
// `huecap capture --report report.json` writes it; the capture summary prints the same figures.
#include <filesystem>
#include <string>

#include "huecap/capture/stereo_capture.hpp"

namespace huecap {

// JSON text: {"format": "huecap-label-report", "version": 1, "frames", "rate", "points",
// "labelled", "unlabelled_points", "unlabelled_trajectories", "markers": [{"name", "labelled",
// "unlabelled", "gaps", "longest_gap", "swaps_repaired"}]}.
std::string label_report_json(const CaptureResult& result, double rate);

// Writes label_report_json atomically; throws Error naming the file when it cannot.
void write_label_report(const CaptureResult& result, double rate, const std::filesystem::path& file);

}  // namespace huecap
