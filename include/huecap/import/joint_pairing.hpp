#pragma once
// Pairing the joints of two skeletons (a motion and the rig it is retargeted onto) through the
// joint name maps (huecap/io/name_map.hpp), or through explicit pairs a user gives.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "huecap/io/name_map.hpp"
#include "huecap/skeleton.hpp"

namespace huecap {

// Which source joint drives each target joint (-1: none, left at rest).
struct JointPairing {
    std::vector<int> source_of_target;
    std::string source_scheme, target_scheme;  // map names, or "explicit"
    // Canonical name -> (source joint, target joint), for the joints both sides have.
    std::map<std::string, std::pair<int, int>> canonical;
    int mapped_count() const;
};

// Both skeletons' schemes detected among `maps`, joints paired through the canonical names.
JointPairing pair_joints(const Skeleton& source, const Skeleton& target, const std::vector<NameMap>& maps);
// From explicit pairs {source joint name: target joint name}; throws Error for a name that is not
// in its skeleton.
JointPairing pair_joints(const Skeleton& source, const Skeleton& target,
                         const std::map<std::string, std::string>& pairs);

// A user's --map file: either a naming scheme (same format as the built-in maps, tried before
// them) or {"pairs": {"SourceJoint": "TargetJoint", ...}}.
JointPairing pair_joints_with_map_file(const Skeleton& source, const Skeleton& target,
                                       const std::filesystem::path& map_file);

}  // namespace huecap
