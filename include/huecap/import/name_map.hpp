#pragma once
// Joint name maps: how a naming scheme (huecap's own, CMU BVH, Mixamo, Unreal mannequin,
// Bandai-Namco...) names the joints retargeting cares about. Each map sends huecap's canonical
// joint names (pelvis, spine, chest, neck, head, l_/r_ clavicle shoulder elbow wrist hip knee
// ankle toe) to the names a scheme uses. The built-in maps are JSON data in skeletons/maps/
// (see its README.md).
//
// Names are compared case-insensitively and without a namespace ("mixamorig:Hips" and
// "Armature|Hips" both compare as "hips"); a scheme's "prefixes" (e.g. "mixamorig") only help
// to tell schemes apart that use the same short names.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

namespace huecap {

struct NameMap {
    std::string name;
    std::string description;
    std::vector<std::string> prefixes;
    std::map<std::string, std::vector<std::string>> joints;  // canonical -> alternatives, in order
};

// The canonical names, in skeleton order (pelvis first).
const std::vector<std::string>& canonical_joint_names();

// Throws ParseError naming `origin` for malformed JSON, a missing "joints" object or a canonical
// name huecap does not know.
NameMap parse_name_map(const std::string& json_text, const std::string& origin);
NameMap read_name_map(const std::filesystem::path& path);

// skeletons/maps next to the source tree, or $HUECAP_SKELETONS/maps.
std::filesystem::path name_maps_dir();
// Every *.json in name_maps_dir(), sorted by name. Throws Error when the folder is missing.
std::vector<NameMap> builtin_name_maps();

// Canonical name -> joint index for the joints of `skeleton` the map names.
std::map<std::string, int> match_joints(const Skeleton& skeleton, const NameMap& map);
// How well a map fits: joints matched, plus a bonus when the skeleton uses its prefix.
int name_map_score(const Skeleton& skeleton, const NameMap& map);
// The best-fitting map. Throws Error when no map names at least 4 of the skeleton's joints.
const NameMap& detect_name_map(const Skeleton& skeleton, const std::vector<NameMap>& maps);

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
