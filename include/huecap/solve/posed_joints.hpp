#pragma once
// Which joints a take poses. A joint with a target is posed from the markers; one without a
// target but with a targeted joint below it is placed between its neighbours by the IK (a lumbar
// joint, a clavicle, a knee whose markers are missing); one with nothing targeted below it
// keeps the template's rest rotation (an arm nobody marked). The report lists the three groups
// and warns when the marker set could not define some of its joints.
#include <string>
#include <utility>
#include <vector>

#include "huecap/skeleton.hpp"
#include "huecap/solve/fit_report.hpp"
#include "huecap/solve/joint_targets.hpp"

namespace huecap {

// Fills report.posed_joints, placed_joints, rest_joints, undefined_joints and a warning.
void report_posed_joints(const Skeleton& skeleton, const JointTargets& targets,
                         const std::vector<std::pair<std::string, std::string>>& undefined,
                         const std::string& marker_set, FitReport& report);

}  // namespace huecap
