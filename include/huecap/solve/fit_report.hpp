#pragma once
// The fit report of a solve: how far the skeleton's joints stay from their targets, which
// gaps were bridged or left, and the calibrated bone lengths. Printed by `huecap solve` and
// written as JSON with --report.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/solve/motion_quality.hpp"

namespace huecap {

struct TargetFit {
    std::string joint;
    std::string markers;      // the markers its target is made of
    int frames_seen = 0;      // frames with a measured (not interpolated) target
    double mean_mm = 0.0;     // mean distance joint - target over those frames
    double max_mm = 0.0;
};

struct GapReport {
    std::string joint;
    int first_frame = 0;      // frame numbers as the take counts them
    int last_frame = 0;
    bool filled = false;
};

struct FitReport {
    std::string markers_file, marker_set, skeleton;
    int frames = 0;
    int joints = 0;
    int solved_frames = 0;              // frames with at least one target
    std::vector<int> unsolved_frames;   // frame numbers that kept the previous pose
    double mean_residual_mm = 0.0;      // over all measured targets of all frames
    double max_residual_mm = 0.0;
    double rms_residual_mm = 0.0;
    std::vector<TargetFit> per_target;
    std::vector<GapReport> gaps;
    std::vector<std::pair<std::string, double>> bone_lengths_m;  // joint, distance to its parent
    std::vector<std::string> unused_markers;
    std::vector<std::string> skipped_joints;
    // What was decided: how the marker set was chosen ("given", "matched", "inferred"), which
    // file label each set marker was matched to, which joints the take could pose.
    std::string marker_set_choice;
    std::vector<std::pair<std::string, std::string>> name_mapping;  // set marker -> file label
    std::vector<std::string> posed_joints;      // with a target from the markers
    std::vector<std::string> placed_joints;     // no target: placed between targeted neighbours
    std::vector<std::string> rest_joints;       // nothing below them seen: the template's rest rotation
    std::vector<std::pair<std::string, std::string>> undefined_joints;  // joint, what it lacked
    std::vector<std::string> warnings;
    double lowpass_hz = 0.0;
    bool temporal = false;              // the temporal solve smoothed the per-frame poses
    double noise_mm = 0.0;              // the targets' reference noise it weighed them by
    int max_gap_frames = 0;
    // Targets of a hidden knee or elbow (or of the ankle or wrist below it) placed from the
    // limb's bend: continuity and the limb's triangle (solve/hidden_hinges.hpp).
    int hidden_limb_samples = 0;
    double solve_seconds = 0.0;
    std::vector<JointJitter> jitter;    // per joint, RMS acceleration
    std::vector<FootSlide> feet;        // per foot with contacts on: stance frames and slide
};

std::string fit_report_json(const FitReport& report);
void write_fit_report(const FitReport& report, const std::filesystem::path& path);
// A few lines for the terminal: residuals, worst targets, gaps, bone lengths.
std::string fit_report_summary(const FitReport& report);

}  // namespace huecap
