#include "huecap/solve/bend_angles.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace huecap {

namespace {

constexpr double kDeg = 180.0 / M_PI;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * kDeg;
}

struct Frame {
    Eigen::Vector3d x, y, z;  // left, up, forward
};

}  // namespace

int BendAngles::find(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

BendAngles compute_bend_angles(const Clip& clip, const std::vector<int>& roles) {
    auto role = [&](Role r) { return roles[static_cast<int>(r)]; };
    using P = std::vector<Eigen::Vector3d>;
    std::vector<std::pair<std::string, std::function<double(const P&, const Frame&)>>> defs;
    auto have = [&](std::initializer_list<Role> rs) {
        return std::all_of(rs.begin(), rs.end(), [&](Role r) { return role(r) >= 0; });
    };
    const int pelvis = role(Role::Pelvis);
    const int up_joint = role(Role::Neck) >= 0 ? role(Role::Neck) : role(Role::Chest);
    const bool pelvis_frame = have({Role::LeftHip, Role::RightHip}) && pelvis >= 0 && up_joint >= 0;
    struct Side {
        const char* prefix;
        Role hip, knee, ankle, toe, shoulder, elbow, wrist;
        double out;  // +1 left (x), -1 right
    };
    const Side sides[2] = {
        {"l_", Role::LeftHip, Role::LeftKnee, Role::LeftAnkle, Role::LeftToe, Role::LeftShoulder, Role::LeftElbow, Role::LeftWrist, 1.0},
        {"r_", Role::RightHip, Role::RightKnee, Role::RightAnkle, Role::RightToe, Role::RightShoulder, Role::RightElbow, Role::RightWrist, -1.0}};
    for (const Side& s : sides) {
        const std::string pre = s.prefix;
        const int hip = role(s.hip), knee = role(s.knee), ankle = role(s.ankle), toe = role(s.toe);
        const int sh = role(s.shoulder), el = role(s.elbow), wr = role(s.wrist);
        const double out = s.out;
        if (pelvis_frame && hip >= 0 && knee >= 0) {
            defs.emplace_back(pre + "hip_flexion", [=](const P& p, const Frame& f) {
                const Eigen::Vector3d d = p[knee] - p[hip];
                return std::atan2(d.dot(f.z), -d.dot(f.y)) * kDeg;
            });
            defs.emplace_back(pre + "hip_abduction", [=](const P& p, const Frame& f) {
                const Eigen::Vector3d d = (p[knee] - p[hip]).normalized();
                return std::asin(std::clamp(out * d.dot(f.x), -1.0, 1.0)) * kDeg;
            });
        }
        if (hip >= 0 && knee >= 0 && ankle >= 0)
            defs.emplace_back(pre + "knee_flexion", [=](const P& p, const Frame&) {
                return angle_between(p[knee] - p[hip], p[ankle] - p[knee]);
            });
        if (knee >= 0 && ankle >= 0 && toe >= 0) {
            // Zero in the rest pose (standing), whatever height the toe joint has.
            const auto rest = clip.skeleton.rest_positions();
            const double neutral = angle_between(rest[knee] - rest[ankle], rest[toe] - rest[ankle]);
            defs.emplace_back(pre + "ankle_dorsiflexion", [=](const P& p, const Frame&) {
                return neutral - angle_between(p[knee] - p[ankle], p[toe] - p[ankle]);
            });
        }
        if (sh >= 0 && el >= 0 && wr >= 0)
            defs.emplace_back(pre + "elbow_flexion", [=](const P& p, const Frame&) {
                return angle_between(p[el] - p[sh], p[wr] - p[el]);
            });
        if (pelvis_frame && sh >= 0 && el >= 0)
            defs.emplace_back(pre + "shoulder_elevation", [=](const P& p, const Frame& f) {
                return angle_between(p[el] - p[sh], -f.y);
            });
    }
    if (pelvis_frame) {
        defs.emplace_back("trunk_lean_forward", [=](const P& p, const Frame& f) {
            const Eigen::Vector3d u = p[up_joint] - p[pelvis];
            Eigen::Vector3d fwd(f.z.x(), 0, f.z.z());
            fwd = fwd.norm() > 1e-9 ? fwd.normalized() : Eigen::Vector3d::UnitZ();
            return std::atan2(u.dot(fwd), u.y()) * kDeg;
        });
        defs.emplace_back("trunk_lean_side", [=](const P& p, const Frame& f) {
            const Eigen::Vector3d u = p[up_joint] - p[pelvis];
            Eigen::Vector3d left(f.x.x(), 0, f.x.z());
            left = left.norm() > 1e-9 ? left.normalized() : Eigen::Vector3d::UnitX();
            return std::atan2(u.dot(left), u.y()) * kDeg;
        });
    }
    BendAngles out;
    for (const auto& d : defs) out.names.push_back(d.first);
    out.frames = clip.frame_count();
    out.degrees.reserve(static_cast<std::size_t>(out.frames) * defs.size());
    std::vector<Eigen::Isometry3d> world;
    P p(clip.joint_count());
    for (int f = 0; f < out.frames; ++f) {
        world_transforms(clip, f, world);
        for (int j = 0; j < clip.joint_count(); ++j) p[j] = world[j].translation();
        Frame fr{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
        if (pelvis_frame) {
            fr.x = (p[role(Role::LeftHip)] - p[role(Role::RightHip)]).normalized();
            const Eigen::Vector3d up = p[up_joint] - p[pelvis];
            fr.y = (up - fr.x * fr.x.dot(up)).normalized();
            fr.z = fr.x.cross(fr.y);
        }
        for (const auto& d : defs) out.degrees.push_back(d.second(p, fr));
        out.root_positions.push_back(p[0]);
    }
    return out;
}

}  // namespace huecap
