#include "huecap/skeleton.hpp"

#include <algorithm>
#include <set>

#include "huecap/error.hpp"

namespace huecap {

const char* channel_name(Channel c) {
    static const char* const names[] = {"Xposition", "Yposition", "Zposition",
                                        "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<int>(c)];
}

bool is_rotation(Channel c) { return static_cast<int>(c) >= 3; }

Axis channel_axis(Channel c) { return static_cast<Axis>(static_cast<int>(c) % 3); }

bool Joint::has_position_channels() const {
    return std::any_of(channels.begin(), channels.end(), [](Channel c) { return !is_rotation(c); });
}

RotationOrder Joint::rotation_order() const {
    RotationOrder order = kOrderZXY;
    int n = 0;
    for (Channel c : channels)
        if (is_rotation(c) && n < 3) order[n++] = channel_axis(c);
    return n == 3 ? order : kOrderZXY;
}

int Skeleton::find(const std::string& name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

std::vector<int> Skeleton::children(int joint) const {
    std::vector<int> out;
    for (int i = joint + 1; i < joint_count(); ++i)
        if (joints[i].parent == joint) out.push_back(i);
    return out;
}

void Skeleton::validate() const {
    if (joints.empty()) throw Error("skeleton has no joints");
    std::set<std::string> seen;
    for (int i = 0; i < joint_count(); ++i) {
        const Joint& j = joints[i];
        if (j.name.empty()) throw Error("skeleton joint " + std::to_string(i) + " has no name");
        if (!seen.insert(j.name).second) throw Error("skeleton joint name repeats: " + j.name);
        if (i == 0 ? j.parent != kNoParent : (j.parent < 0 || j.parent >= i))
            throw Error("skeleton joint " + j.name + " is not in depth-first order");
        if (!j.offset.allFinite()) throw Error("skeleton joint " + j.name + " has a non-finite offset");
    }
}

std::vector<Eigen::Vector3d> Skeleton::rest_positions() const {
    std::vector<Eigen::Vector3d> p(joints.size());
    for (std::size_t i = 0; i < joints.size(); ++i)
        p[i] = (joints[i].parent == kNoParent ? Eigen::Vector3d::Zero() : p[joints[i].parent]) +
               joints[i].offset;
    return p;
}

double Skeleton::rest_height() const {
    const auto p = rest_positions();
    double lo = 0, hi = 0;
    bool first = true;
    auto take = [&](double y) {
        lo = first ? y : std::min(lo, y);
        hi = first ? y : std::max(hi, y);
        first = false;
    };
    for (std::size_t i = 0; i < joints.size(); ++i) {
        take(p[i].y());
        if (joints[i].end_site) take((p[i] + *joints[i].end_site).y());
    }
    return hi - lo;
}

std::vector<Channel> default_channels(bool with_position, const RotationOrder& order) {
    std::vector<Channel> c;
    if (with_position) c = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    for (Axis a : order) c.push_back(static_cast<Channel>(3 + static_cast<int>(a)));
    return c;
}

}  // namespace huecap
