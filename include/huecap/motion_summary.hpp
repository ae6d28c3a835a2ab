#pragma once
// What a motion holds, without its poses: what `huecap info` prints. A BVH file gives it without
// composing one rotation (read_bvh_summary); any Clip gives it by summarise().
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/skeleton.hpp"

namespace huecap {

struct MotionSummary {
    Skeleton skeleton;  // offsets and `translates` as the reader sets them
    double rate = 0.0;  // frames per second
    int first_frame = 1;
    int frames = 0;
    std::vector<std::string> translating_joints;  // as translating_joints(const Clip&)

    double duration() const { return rate > 0 ? frames / rate : 0.0; }
};

MotionSummary summarise(const Clip& clip);

}  // namespace huecap
