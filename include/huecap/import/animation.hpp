#pragma once
// Assimp animations (node channels, ticks per second) sampled into a huecap::Clip: the skeleton
// of node_skeleton.hpp, world-aligned rest, local rotations relative to that rest, metres, Y up.
// World joint positions equal those of the file's nodes at every sampled time.
#include <filesystem>
#include <string>

#include "huecap/clip.hpp"

namespace huecap {

class AssimpScene;
struct NodeSkeleton;

struct AnimationImportOptions {
    std::string animation;  // name of the take; empty: the first one
    double rate = 0.0;      // frames per second; 0: from the key spacing (e.g. 24, 30, 120)
};

// Keys are interpolated linearly (rotations by slerp), clamped before the first and after the
// last key. Frame 1 is the time of the earliest key. A file without animations gives a one-frame
// clip in the rest pose. Throws Error (assimp's reason, or a take name that does not exist).
Clip import_animation(const std::filesystem::path& path, const AnimationImportOptions& options = {});
Clip sample_animation(const AssimpScene& scene, const NodeSkeleton& skeleton,
                      const AnimationImportOptions& options = {});

}  // namespace huecap
