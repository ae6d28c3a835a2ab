#pragma once
// Binary FBX 7.4 writer, huecap's own (assimp's FBX export drops animation): what game
// pipelines (Unity, Unreal, Godot, MotionBuilder, Maya) import.
//
// What a written file holds:
// - GlobalSettings: Y up, +Z front, +X side (right-handed), centimetres (UnitScaleFactor 1, so
//   importers show the take at true size), the take's rate as the time mode (120, 100, 60, 50,
//   48, 30, 29.97, 25, 24, 23.976, 96, 72, 59.94, 119.88 by their own modes, anything else as a
//   custom rate in CustomFrameRate);
// - one LimbNode model (with its LimbNode node attribute) per joint, named after it, parented as
//   in the skeleton, its rest transform the joint's offset (Lcl Translation, cm) with no
//   rotation; End Sites as leaf LimbNodes "<joint>_End" (option end_sites);
// - for a clip with frames: one AnimationStack and AnimationLayer "Take"; per joint an
//   "Lcl Rotation" curve node (X, Y, Z curves, Euler degrees in the joint's own order, its
//   BVH channel order (Joint::rotation_order), set as the model's RotationOrder; unwrapped frame to frame)
//   and, where the translation moves (translation_moves: the root, joints with position
//   channels), an "Lcl Translation" one; key k at k / rate seconds (fbx_frame_rate), linear;
//   the stack spans (frames - 1) / rate;
// - given a character (FbxWriteOptions::character, what `--onto RIG` reads from the rig), its
//   skinned meshes: a Mesh model at the origin per mesh name with its Geometry (control points
//   in world space at the bind pose, cm; triangles; normals by polygon vertex; a material per
//   polygon), Phong materials with the parts' base colours, a Skin with one Cluster per
//   weighted joint (at most four influences per vertex, as pack_character_part packs them) and
//   a BindPose (see fbx_character.hpp).
#include <filesystem>
#include <string>

#include "huecap/clip.hpp"
#include "huecap/exporters/character_mesh.hpp"

namespace huecap {

struct FbxWriteOptions {
    bool end_sites = true;  // End Sites as leaf joints "<joint>_End"
    // A user's skinned character, bound to the clip's joints by name. Not owned; must outlive
    // the call.
    const CharacterMesh* character = nullptr;
};

// FBX's RotationOrder enum (0 eEulerXYZ ... 5 eEulerZYX) for a huecap order: {Z, X, Y} (BVH
// "Zrotation Xrotation Yrotation", R = Rz Rx Ry) is eEulerYXZ (3). Throws Error for an order that
// repeats an axis.
int fbx_rotation_order(const RotationOrder& order);

// FBX time mode for a rate (frames per second): its own mode where FBX has one (within 1e-5 of
// it: BVH frame times carry about six digits), else 14 (custom).
int fbx_time_mode(double rate);
// The rate the file is written at: the named mode's exact rate, else `rate` itself. Keys sit at
// k / fbx_frame_rate(rate) seconds.
double fbx_frame_rate(double rate);

// Written to a temporary file and renamed into place. Throws Error as Clip::validate says, and
// for a character mesh as pack_character_part says.
void write_fbx(const Clip& clip, const std::filesystem::path& path, const FbxWriteOptions& options = {});
// The file's bytes.
std::string fbx_to_bytes(const Clip& clip, const FbxWriteOptions& options = {});

}  // namespace huecap
