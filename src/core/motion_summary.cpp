#include "huecap/motion_summary.hpp"

namespace huecap {

MotionSummary summarise(const Clip& clip) {
    MotionSummary s;
    s.skeleton = clip.skeleton;
    s.rate = clip.rate;
    s.first_frame = clip.first_frame;
    s.frames = clip.frame_count();
    s.translating_joints = translating_joints(clip);
    return s;
}

}  // namespace huecap
