#include "huecap/import/onto.hpp"

#include "huecap/error.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/character.hpp"
#include "huecap/import/joint_pairing.hpp"
#include "huecap/io/read.hpp"

namespace huecap {

Skeleton read_rig_skeleton(const std::filesystem::path& rig) {
    if (is_assimp_file(rig)) return import_character(rig).skeleton;
    if (lower_extension(rig) == ".bvh") return read_motion(rig).skeleton;
    throw Error(rig.string() + ": a rig is read from FBX, Collada (.dae), glTF/GLB, X, MD5 or BVH");
}

Clip retarget_onto(const Clip& motion, const std::filesystem::path& rig,
                   const std::optional<std::filesystem::path>& map_file, RetargetReport* report) {
    const Skeleton target = read_rig_skeleton(rig);
    const JointPairing pairing = map_file ? pair_joints_with_map_file(motion.skeleton, target, *map_file)
                                          : pair_joints(motion.skeleton, target, builtin_name_maps());
    return retarget(motion, target, pairing, {}, report);
}

}  // namespace huecap
