#include "huecap/solve/fit_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "huecap/atomic_file.hpp"

namespace huecap {

std::string fit_report_json(const FitReport& r) {
    using nlohmann::ordered_json;
    ordered_json j;
    j["markers_file"] = r.markers_file;
    j["marker_set"] = r.marker_set;
    j["skeleton"] = r.skeleton;
    j["frames"] = r.frames;
    j["joints"] = r.joints;
    j["solved_frames"] = r.solved_frames;
    j["unsolved_frames"] = r.unsolved_frames;
    j["mean_residual_mm"] = r.mean_residual_mm;
    j["max_residual_mm"] = r.max_residual_mm;
    j["rms_residual_mm"] = r.rms_residual_mm;
    j["lowpass_hz"] = r.lowpass_hz;
    j["temporal_solve"] = r.temporal;
    j["target_noise_mm"] = r.noise_mm;
    j["hidden_limb_samples"] = r.hidden_limb_samples;
    j["max_gap_frames"] = r.max_gap_frames;
    j["solve_seconds"] = r.solve_seconds;
    ordered_json per = ordered_json::array();
    for (const auto& t : r.per_target)
        per.push_back({{"joint", t.joint}, {"markers", t.markers}, {"frames_seen", t.frames_seen},
                       {"mean_mm", t.mean_mm}, {"max_mm", t.max_mm}});
    j["per_marker"] = per;
    ordered_json gaps = ordered_json::array();
    for (const auto& g : r.gaps)
        gaps.push_back({{"joint", g.joint}, {"first_frame", g.first_frame}, {"last_frame", g.last_frame},
                        {"frames", g.last_frame - g.first_frame + 1}, {"filled", g.filled}});
    j["gaps"] = gaps;
    ordered_json bones = ordered_json::object();
    for (const auto& [name, length] : r.bone_lengths_m) bones[name] = length;
    j["bone_lengths_m"] = bones;
    ordered_json jitter = ordered_json::object();
    for (const auto& q : r.jitter) jitter[q.joint] = q.rms_acceleration;
    j["jitter_rms_acceleration_m_s2"] = jitter;
    ordered_json feet = ordered_json::array();
    auto number = [](double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); };
    for (const auto& f : r.feet)
        feet.push_back({{"foot", f.foot}, {"stance_frames", f.stance_frames}, {"ankle_slide_m_s", number(f.ankle_speed)},
                        {"toe_slide_m_s", number(f.toe_speed)}});
    j["foot_contacts"] = feet;
    j["unused_markers"] = r.unused_markers;
    j["skipped_joints"] = r.skipped_joints;
    j["marker_set_choice"] = r.marker_set_choice;
    ordered_json mapping = ordered_json::object();
    for (const auto& [marker, label] : r.name_mapping) mapping[marker] = label;
    j["name_mapping"] = mapping;
    j["posed_joints"] = r.posed_joints;
    j["placed_joints"] = r.placed_joints;
    j["rest_joints"] = r.rest_joints;
    ordered_json undefined = ordered_json::object();
    for (const auto& [joint, why] : r.undefined_joints) undefined[joint] = why;
    j["undefined_joints"] = undefined;
    j["warnings"] = r.warnings;
    return j.dump(2) + "\n";
}

void write_fit_report(const FitReport& r, const std::filesystem::path& path) {
    write_file_atomically(path, fit_report_json(r));
}

std::string fit_report_summary(const FitReport& r) {
    std::string s;
    char buf[256];
    std::snprintf(buf, sizeof buf, "solved %d of %d frames, %d joints: residual mean %.1f mm, max %.1f mm\n",
                  r.solved_frames, r.frames, r.joints, r.mean_residual_mm, r.max_residual_mm);
    s += buf;
    std::vector<TargetFit> worst = r.per_target;
    std::sort(worst.begin(), worst.end(), [](const TargetFit& a, const TargetFit& b) { return a.mean_mm > b.mean_mm; });
    s += "  per target (mean / max mm):";
    for (const auto& t : worst) {
        std::snprintf(buf, sizeof buf, " %s %.1f/%.1f", t.joint.c_str(), t.mean_mm, t.max_mm);
        s += buf;
    }
    s += "\n";
    int filled = 0, open = 0;
    for (const auto& g : r.gaps) (g.filled ? filled : open)++;
    std::snprintf(buf, sizeof buf, "  gaps: %d bridged (up to %d frames), %d left open", filled, r.max_gap_frames, open);
    s += buf;
    int listed = 0;
    for (const auto& g : r.gaps) {
        if (g.filled || listed++ >= 8) continue;
        std::snprintf(buf, sizeof buf, "%s %s %d-%d", listed == 1 ? ":" : ",", g.joint.c_str(), g.first_frame, g.last_frame);
        s += buf;
    }
    if (r.hidden_limb_samples > 0) {
        std::snprintf(buf, sizeof buf, "\n  hidden knees and elbows: %d targets placed from the limb's bend", r.hidden_limb_samples);
        s += buf;
    }
    s += "\n  bone lengths (m):";
    for (const auto& [name, length] : r.bone_lengths_m) {
        if (length <= 0) continue;
        std::snprintf(buf, sizeof buf, " %s %.3f", name.c_str(), length);
        s += buf;
    }
    s += "\n";
    if (!r.jitter.empty()) {
        std::vector<JointJitter> worst = r.jitter;
        std::sort(worst.begin(), worst.end(), [](const JointJitter& a, const JointJitter& b) { return a.rms_acceleration > b.rms_acceleration; });
        s += "  jitter (RMS acceleration, m/s^2), highest:";
        for (std::size_t i = 0; i < worst.size() && i < 6; ++i) {
            std::snprintf(buf, sizeof buf, " %s %.2f", worst[i].joint.c_str(), worst[i].rms_acceleration);
            s += buf;
        }
        s += "\n";
    }
    for (const auto& f : r.feet) {
        std::snprintf(buf, sizeof buf, "  %s foot: %d stance frames, slide ankle %.3f m/s, toe %.3f m/s\n", f.foot.c_str(),
                      f.stance_frames, f.ankle_speed, f.toe_speed);
        s += buf;
    }
    if (!r.marker_set_choice.empty()) s += "  marker set " + r.marker_set + " (" + r.marker_set_choice + ")\n";
    auto list = [&](const char* what, const std::vector<std::string>& joints) {
        if (joints.empty()) return;
        s += what;
        for (const auto& j : joints) s += " " + j;
        s += "\n";
    };
    std::string renamed;  // the matches that normalising made (LASI <- L_ASIS)
    for (const auto& [marker, label] : r.name_mapping)
        if (marker != label) renamed += " " + marker + "<-" + label;
    if (!renamed.empty()) s += "  markers matched by spelling:" + renamed + "\n";
    list("  joints posed from the markers:", r.posed_joints);
    list("  joints placed between their neighbours:", r.placed_joints);
    list("  joints not posed (template rest pose):", r.rest_joints);
    if (!r.unused_markers.empty()) {
        s += "  markers not used by the marker set:";
        for (const auto& m : r.unused_markers) s += " " + m;
        s += "\n";
    }
    return s;
}

}  // namespace huecap
