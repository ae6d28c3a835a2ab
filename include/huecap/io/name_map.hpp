#pragma once
// Joint name maps, huecap's one joint vocabulary: how a naming scheme (huecap's own, CMU BVH,
// Mixamo, Unreal mannequin, Bandai-Namco, OpenSim, Unity humanoid, hand-made rigs...) names the
// canonical joints (pelvis, spine, chest, neck, head, l_/r_ clavicle shoulder elbow wrist hip knee
// ankle toe). Retargeting pairs joints through them and the solver's role guessing reads its
// roles (the canonical names minus spine and clavicles) from them. The shipped maps are JSON data
// in skeletons/maps/ (see its README.md).
//
// Names compare by joint_name_key(): without a namespace, case or separators, so "mixamorig:Hips",
// "Armature|Hips" and "HIPS" are one name, and so are "L_Thigh", "l-thigh" and "LThigh". A
// scheme's "prefixes" (e.g. "mixamorig") only help to tell schemes apart that use the same names.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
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

// What two joint names are compared by: the part after the last ':' or '|' (a subject, file or
// armature namespace), letters and digits only, lower case. "mixamorig:Left_Up-Leg" -> "leftupleg".
std::string joint_name_key(std::string_view name);

// Throws ParseError naming `origin` for malformed JSON, a missing "joints" object or a canonical
// name huecap does not know.
NameMap parse_name_map(const std::string& json_text, const std::string& origin);
NameMap read_name_map(const std::filesystem::path& path);

// skeletons/maps in the data folder (skeletons_dir()).
std::filesystem::path name_maps_dir();
// Every *.json in name_maps_dir(), sorted by name. Throws Error when the folder is missing.
std::vector<NameMap> builtin_name_maps();
// builtin_name_maps() read once per maps folder and kept (role guessing runs for every rig).
const std::vector<NameMap>& shipped_name_maps();

// Canonical name -> joint index for the joints of `skeleton` the map names (the first of a
// canonical name's alternatives the skeleton has; a joint serves one canonical name).
std::map<std::string, int> match_joints(const Skeleton& skeleton, const NameMap& map);
// How well a map fits: joints matched, plus 100 when the skeleton uses one of its prefixes.
int name_map_score(const Skeleton& skeleton, const NameMap& map);
// The maps that name any joint of `skeleton`, best fit first (ties in the order given).
std::vector<const NameMap*> name_maps_by_fit(const Skeleton& skeleton, const std::vector<NameMap>& maps);
// The best-fitting map. Throws Error when no map names at least 4 of the skeleton's joints.
const NameMap& detect_name_map(const Skeleton& skeleton, const std::vector<NameMap>& maps);

}  // namespace huecap
