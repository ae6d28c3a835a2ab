#pragma once
// What an animator sees first in a solved take: jitter (RMS acceleration of each joint's world
// position, m/s^2, second differences over frames) and feet that slide while they stand (mean
// horizontal speed of the ankle and toe over the stance frames, m/s).
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/solve/foot_contacts.hpp"

namespace huecap {

struct JointJitter {
    std::string joint;
    double rms_acceleration = 0.0;  // m/s^2
};

struct FootSlide {
    std::string foot;
    int stance_frames = 0;
    double ankle_speed = 0.0;  // m/s, mean horizontal during stance; NaN without stance frames
    double toe_speed = 0.0;    // NaN without a toe or stance frames
};

std::vector<JointJitter> joint_jitter(const Clip& clip);
std::vector<FootSlide> foot_slide(const Clip& clip, const FootContacts& contacts);

}  // namespace huecap
