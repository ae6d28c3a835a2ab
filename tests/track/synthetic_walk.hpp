#pragma once
// A procedural walk wearing the paper15 colour markers (toes left out), for the tracker tests:
// legs and arms swing in opposite phase, knees of one colour pass each other every step, and
// between `cross_from` and `cross_to` the two wrists (one colour) sweep across the body and
// cross within a few centimetres.
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "huecap/track/tracker_model.hpp"

namespace huecap::test {

enum Colour { red, yellow, green, cyan, blue, magenta };

struct WalkMarker {
    const char* name;
    int colour;
};

inline const std::vector<WalkMarker>& walk_markers() {
    static const std::vector<WalkMarker> m = {
        {"pelvis", yellow},   {"chest", cyan},     {"neck", yellow},    {"head", magenta},
        {"l_shoulder", red},  {"l_elbow", blue},   {"l_wrist", magenta}, {"r_shoulder", green},
        {"r_elbow", blue},    {"r_wrist", magenta}, {"l_hip", red},      {"l_knee", cyan},
        {"l_ankle", red},     {"r_hip", green},    {"r_knee", cyan},    {"r_ankle", green}};
    return m;
}

// How the arms move: swing forwards and back (degrees either way) with the step, elbows bent by
// bend_deg plus a wave of bend_wave_deg in step with the swing.
struct ArmMotion {
    double swing_deg = 20.0;
    double bend_deg = 25.0;
    double bend_wave_deg = 0.0;
    double bend_phase = 0.0;
};

struct WalkSettings {
    double rate = 30.0;
    double speed_m_s = 1.3;
    double step_hz = 0.9;
    double scale = 1.0;       // actor size relative to the tracker's rest pose
    double heading_rad = 0.0; // walking direction: 0 is +Z (towards a default-pose rig)
    Eigen::Vector3d start = Eigen::Vector3d(0, 0, -7);
    int cross_from = -1, cross_to = -1;  // frames of the wrist crossing, or -1
    ArmMotion arms;
    double arm_hz = 0.0;  // arm swing frequency; 0: with the step
    double start_s = 0.0; // time into the motion of the first frame (a take starting mid-motion)
    // Moves the neck and head markers up (+) or down from the tracker's rest pose: an actor
    // built, or a suit worn, unlike the rest pose.
    double neck_shift_m = 0.0, head_shift_m = 0.0;
};

// Local body frame: x the actor's left, y up, z forward; metres.
inline std::vector<Eigen::Vector3d> walk_pose_local(double phase, double arm_cross, const ArmMotion& arms = {}) {
    const double deg = M_PI / 180.0;
    std::vector<Eigen::Vector3d> p(16);
    const double bob = 0.02 * std::cos(2 * phase);
    p[0] = {0, 0.95 + bob, 0};
    p[1] = {0, 1.22 + bob, 0.02};
    p[2] = {0, 1.43 + bob, 0.02};
    p[3] = {0, 1.60 + bob, 0.05};
    p[4] = {0.19, 1.40 + bob, 0};
    p[7] = {-0.19, 1.40 + bob, 0};
    p[10] = {0.09, 0.89 + bob, 0};
    p[13] = {-0.09, 0.89 + bob, 0};
    auto leg = [&](int hip, double s) {
        const double thigh = 25 * deg * std::sin(s), knee = 35 * deg * std::max(0.0, std::sin(s + M_PI / 2));
        p[static_cast<std::size_t>(hip + 1)] = p[static_cast<std::size_t>(hip)] + 0.43 * Eigen::Vector3d(0, -std::cos(thigh), std::sin(thigh));
        p[static_cast<std::size_t>(hip + 2)] = p[static_cast<std::size_t>(hip + 1)] + 0.43 * Eigen::Vector3d(0, -std::cos(thigh - knee), std::sin(thigh - knee));
    };
    leg(10, phase);
    leg(13, phase + M_PI);
    auto arm = [&](int shoulder, double s, double side) {
        // Arm swing fades out while the wrists cross, so they meet at one height and depth.
        const double fade = std::max(0.0, 1 - 3 * arm_cross);
        const double swing = -arms.swing_deg * deg * std::sin(s) * fade;
        const double bend = (arms.bend_deg + arms.bend_wave_deg * std::sin(s + arms.bend_phase)) * deg;
        const Eigen::Vector3d sh = p[static_cast<std::size_t>(shoulder)];
        Eigen::Vector3d elbow = sh + 0.29 * Eigen::Vector3d(0.03 * side, -std::cos(swing), std::sin(swing));
        Eigen::Vector3d wrist = elbow + 0.25 * Eigen::Vector3d(0.05 * side, -std::cos(swing + bend), std::sin(swing + bend));
        // Crossing: the wrist sweeps to the other side of the body in front of the belly.
        if (arm_cross > 0) {
            const Eigen::Vector3d target(-side * 0.10 + side * 0.02, 1.05, 0.25 + side * 0.02);
            wrist = wrist + arm_cross * (target - wrist);
            elbow = elbow + 0.5 * arm_cross * (Eigen::Vector3d(0.12 * side, 1.15, 0.18) - elbow);
        }
        // Bones keep their lengths (upper arm 0.29 m, forearm 0.25 m), as a body's do.
        elbow = sh + 0.29 * (elbow - sh).normalized();
        wrist = elbow + 0.25 * (wrist - elbow).normalized();
        p[static_cast<std::size_t>(shoulder + 1)] = elbow;
        p[static_cast<std::size_t>(shoulder + 2)] = wrist;
    };
    arm(4, phase + M_PI, 1.0);
    arm(7, phase, -1.0);
    return p;
}

// World positions of the 16 markers at each frame.
inline std::vector<std::vector<Eigen::Vector3d>> synthetic_walk(int frames, const WalkSettings& s) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(s.heading_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
    std::vector<std::vector<Eigen::Vector3d>> out;
    for (int f = 0; f < frames; ++f) {
        const double t = s.start_s + f / s.rate, phase = 2 * M_PI * s.step_hz * t;
        double cross = 0;
        if (s.cross_from >= 0 && f >= s.cross_from && f <= s.cross_to) {
            const double u = double(f - s.cross_from) / (s.cross_to - s.cross_from);
            cross = std::sin(M_PI * u);  // out and back: the wrists cross twice
        }
        const Eigen::Vector3d root = s.start + R * Eigen::Vector3d(0, 0, s.speed_m_s * (t - s.start_s));
        std::vector<Eigen::Vector3d> frame;
        const double arm_phase = s.arm_hz > 0 ? 2 * M_PI * s.arm_hz * t : phase;
        std::vector<Eigen::Vector3d> pose = walk_pose_local(phase, cross, s.arms);
        if (s.arm_hz > 0) {
            const std::vector<Eigen::Vector3d> swung = walk_pose_local(arm_phase, cross, s.arms);
            for (std::size_t m : {5, 6, 8, 9}) pose[m] = swung[m];
        }
        pose[2].y() += s.neck_shift_m;
        pose[3].y() += s.head_shift_m;
        for (const Eigen::Vector3d& local : pose) frame.push_back(root + R * (s.scale * local));
        out.push_back(frame);
    }
    return out;
}

// Per walk marker: the marker above it on the skeleton (paper15's joint tree), or -1.
inline const std::vector<int>& walk_parents() {
    static const std::vector<int> p = {-1, 0, 1, 2, 1, 4, 5, 1, 7, 8, 0, 10, 11, 0, 13, 14};
    return p;
}

// Colour schemes, per walk marker: paper15's, and the limb-colour suit of skeletons/limbs16.json
// (each arm and each leg one colour, pelvis and chest cyan, neck and head yellow).
inline std::vector<int> paper15_colours() {
    std::vector<int> c;
    for (const WalkMarker& m : walk_markers()) c.push_back(m.colour);
    return c;
}
inline std::vector<int> limb_colours() {
    return {cyan, cyan, yellow, yellow, red, red, red, green, green, green, magenta, magenta, magenta, blue, blue, blue};
}

// The tracker's model: the walk's neutral pose (legs straight, arms hanging), scale 1.
inline TrackerModel walk_tracker_model(const std::vector<int>& colours = paper15_colours()) {
    TrackerModel model;
    const std::vector<Eigen::Vector3d> rest = walk_pose_local(0.0, 0.0);
    for (std::size_t i = 0; i < walk_markers().size(); ++i)
        model.markers.push_back({walk_markers()[i].name, colours[i], rest[i], walk_parents()[i]});
    return model;
}

}  // namespace huecap::test
