#pragma once
// Bend angles like the paper's (it set `xbend` of thigh, knee and ankle), in degrees, computed
// from world joint positions so that they do not depend on how a rig splits rotations between
// joints:
//   knee / elbow flexion   angle between the upper and lower segment (0 = straight)
//   hip flexion            thigh direction in the pelvis frame, sagittal plane (+ = forward)
//   hip abduction          thigh direction out of the sagittal plane (+ = away from the midline)
//   shoulder elevation     angle between the upper arm and the trunk's downward axis
//   ankle dorsiflexion     the rest pose's angle between shank (ankle to knee) and foot (ankle
//                          to toe) minus the current one: 0 standing, + = toes towards the shin
//   trunk lean forward / side   the pelvis-to-neck axis from vertical, in the pelvis's heading
// Pelvis frame: x from right to left hip, y the pelvis-to-neck (or chest) axis made orthogonal,
// z = x cross y (forward). Angles whose joints the skeleton lacks are left out.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct BendAngles {
    std::vector<std::string> names;  // "l_knee_flexion", ...
    int frames = 0;
    std::vector<double> degrees;     // frame-major: frame * names.size() + angle
    std::vector<Eigen::Vector3d> root_positions;  // per frame, metres

    double at(int frame, int angle) const { return degrees[static_cast<std::size_t>(frame) * names.size() + angle]; }
    int find(const std::string& name) const;  // -1 when absent
};

// `roles`: joint index per Role (SkeletonTemplate::roles) for the clip's skeleton.
BendAngles compute_bend_angles(const Clip& clip, const std::vector<int>& roles);

// CSV: "frame,time,root_x,root_y,root_z,<angle names>"; metres and degrees, %.9g.
void write_bend_angles_csv(const BendAngles& angles, double rate, int first_frame,
                           const std::filesystem::path& path);

}  // namespace huecap
