#pragma once
// Where a joint sits in its marker cluster when no static trial says so: from the take's own
// motion. A gait take whose knee and ankle markers were removed after the static trial (OpenSim's
// subject01_walk1) still carries thigh, shank and foot clusters; the knee is the centre of
// rotation between the thigh and shank segments (joint_centre_fit.hpp, SCoRE). Of the segments
// the cluster's segment rotates against, the one whose centre lies at the template's distance
// from the nearest joint the file defines directly (the hip for a knee, 0.43 m) is taken.
#include <Eigen/Core>
#include <map>
#include <string>

#include "huecap/marker_sequence.hpp"
#include "huecap/skeleton.hpp"
#include "huecap/solve/marker_set.hpp"

namespace huecap {

// Joint name -> place in its cluster's frame (as learn_cluster_offsets gives from a static
// trial), for each formula with a cluster whose own markers the take lacks.
std::map<std::string, Eigen::Vector3d> cluster_offsets_from_motion(const MarkerSet& set, const Skeleton& skeleton,
                                                                   const MarkerSequence& markers);

}  // namespace huecap
