#pragma once
// Assimp animations (node channels, ticks per second) sampled into a huecap::Clip: the skeleton
// of node_skeleton.hpp, world-aligned rest, local rotations relative to that rest, metres, Y up.
// World joint positions equal those of the file's nodes at every sampled time.
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/clip.hpp"

namespace huecap {

class AssimpScene;
struct NodeSkeleton;

struct AnimationImportOptions {
    std::string animation;  // name of the take; empty: the first one
    double rate = 0.0;      // frames per second; 0: from the file (see below)
    std::vector<std::string>* warnings = nullptr;  // notes about the rate, when given
};

// The rate, unless options.rate gives one: the rate the file states (FBX GlobalSettings
// TimeMode, or CustomFrameRate for a custom mode), else the key times (glTF, Collada, FBX
// without a TimeMode): frames between the first and last key counted by the median key spacing,
// over the time between them, snapped to a common rate (23.976, 24, 25, 29.97, 30, 48, 50, 59.94,
// 60, ... 120 Hz) or a whole number when within 0.01%. Keys off every common
// rate are sampled at the rate they give, with a note in `warnings` saying to give --rate.
// Frames are sampled on the rate's grid from the first key, so keys a hair off it snap to it.

// Keys are interpolated linearly (rotations by slerp), clamped before the first and after the
// last key. Frame 1 is the time of the earliest key. A file without animations gives a one-frame
// clip in the rest pose. Throws Error (assimp's reason, or a take name that does not exist).
Clip import_animation(const std::filesystem::path& path, const AnimationImportOptions& options = {});
Clip sample_animation(const AssimpScene& scene, const NodeSkeleton& skeleton,
                      const AnimationImportOptions& options = {});

}  // namespace huecap
