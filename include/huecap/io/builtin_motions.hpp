#pragma once
// Motions authored by huecap, so that the synthetic capture and the demo need no external data:
// a procedural walk cycle and a squat on the paper15 skeleton (skeletons/paper15.skeleton.json).
// read_motion("builtin:walk") returns them like any motion file.
#include <string>
#include <vector>

#include "huecap/clip.hpp"

namespace huecap {

struct BuiltinMotionOptions {
    double rate = 30.0;       // frames per second
    double duration_s = 0.0;  // 0: the motion's own length (walk 3 s, squat 4 s)
};

// The paper15 skeleton (the same joints and offsets as skeletons/paper15.skeleton.json): a
// 1.75 m adult in the T-pose, facing +Z, the character's left +X; the root has position channels.
Skeleton paper15_skeleton();

// A walk at about 1.3 m/s along +Z from the origin: hips, knees, ankles and arms follow a
// textbook gait cycle (period 1.1 s), the pelvis is lifted so the lower foot touches the floor
// (y = 0) and advanced so the stance foot does not slide.
Clip builtin_walk(const BuiltinMotionOptions& options = {});
// Squats in place (one every 2 s): knees to 100 degrees, hips half that, heels on the floor,
// chest leaning forward and arms raised for balance.
Clip builtin_squat(const BuiltinMotionOptions& options = {});

// "walk" or "squat". Throws Error naming the built-in motions for anything else.
Clip builtin_motion(const std::string& name, const BuiltinMotionOptions& options = {});
std::vector<std::string> builtin_motion_names();

// "builtin:walk" -> true; what read_motion() accepts in place of a file.
inline constexpr const char* kBuiltinPrefix = "builtin:";
bool is_builtin_motion_spec(const std::string& spec);
// "builtin:walk" -> the walk. Throws Error for an unknown name.
Clip builtin_motion_from_spec(const std::string& spec, const BuiltinMotionOptions& options = {});

}  // namespace huecap
