#include "huecap/solve/foot_contacts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "huecap/atomic_file.hpp"

namespace huecap {

namespace {

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

std::vector<std::vector<Eigen::Vector3d>> all_positions(const Clip& clip) {
    std::vector<std::vector<Eigen::Vector3d>> p(clip.frame_count());
    for (int f = 0; f < clip.frame_count(); ++f) p[f] = world_positions(clip, f);
    return p;
}

}  // namespace

int FootContacts::stance_frames(int foot) const {
    int n = 0;
    for (int f = 0; f < frames; ++f) n += in_stance(f, foot);
    return n;
}

FootContacts detect_foot_contacts(const Clip& clip, const SkeletonTemplate& t, const ContactOptions& o) {
    FootContacts c;
    c.frames = clip.frame_count();
    const std::pair<const char*, std::pair<Role, Role>> sides[] = {{"left", {Role::LeftAnkle, Role::LeftToe}},
                                                                   {"right", {Role::RightAnkle, Role::RightToe}}};
    for (const auto& [name, roles] : sides) {
        if (t.role(roles.first) < 0) continue;
        c.feet.push_back(name);
        c.ankle.push_back(t.role(roles.first));
        c.toe.push_back(t.role(roles.second));
    }
    const int feet = static_cast<int>(c.feet.size());
    c.stance.assign(static_cast<std::size_t>(c.frames) * feet, 0);
    c.floor_m.assign(feet, 0.0);
    if (c.frames < 3 || !(clip.rate > 0)) return c;
    const auto p = all_positions(clip);
    for (int k = 0; k < feet; ++k) {
        const int a = c.ankle[k];
        std::vector<double> heights;
        for (int f = 0; f < c.frames; ++f) heights.push_back(p[f][a].y());
        c.floor_m[k] = percentile(heights, 0.05);
        std::vector<std::uint8_t> s(c.frames, 0);
        for (int f = 0; f < c.frames; ++f) {
            const int f0 = std::max(0, f - 1), f1 = std::min(c.frames - 1, f + 1);
            Eigen::Vector3d v = (p[f1][a] - p[f0][a]) * clip.rate / (f1 - f0);
            v.y() = 0;
            s[f] = v.norm() < o.max_speed && p[f][a].y() < c.floor_m[k] + o.max_height;
        }
        for (int f = 0; f < c.frames;) {  // drop short runs
            int e = f;
            while (e < c.frames && s[e] == s[f]) ++e;
            const bool keep = !s[f] || e - f >= o.min_frames;
            for (int i = f; i < e; ++i) c.stance[static_cast<std::size_t>(i) * feet + k] = keep && s[i];
            f = e;
        }
        // Each run grown over the frames next to it where the ankle is already (or still) low and
        // near the run's place: a smoothed solve arrives at heel strike a frame or two late, and
        // those frames are stance too.
        auto standing = [&](int f) { return c.stance[static_cast<std::size_t>(f) * feet + k] != 0; };
        for (int f = 0; f < c.frames;) {
            if (!standing(f)) {
                ++f;
                continue;
            }
            int e = f;
            Eigen::Vector3d place = Eigen::Vector3d::Zero();
            while (e < c.frames && standing(e)) place += p[e][a], ++e;
            place /= e - f;
            auto near = [&](int i) {
                Eigen::Vector3d d = p[i][a] - place;
                d.y() = 0;
                return !standing(i) && d.norm() < o.plant_radius && p[i][a].y() < c.floor_m[k] + o.max_height;
            };
            for (int i = f - 1; i >= 0 && near(i); --i) c.stance[static_cast<std::size_t>(i) * feet + k] = 1;
            int i = e;
            for (; i < c.frames && near(i); ++i) c.stance[static_cast<std::size_t>(i) * feet + k] = 1;
            f = i;
        }
    }
    return c;
}

namespace {

// Calls run(begin, end) for each run [begin, end) of frames in which `foot` stands, in order.
template <class Run>
void for_each_stance_run(const FootContacts& c, int foot, Run&& run) {
    for (int f = 0; f < c.frames;) {
        if (!c.in_stance(f, foot)) {
            ++f;
            continue;
        }
        int e = f;
        while (e < c.frames && c.in_stance(e, foot)) ++e;
        run(f, e);
        f = e;
    }
}

}  // namespace

void plant_feet(JointTargets& targets, const FootContacts& c, const Clip& solved, const SkeletonTemplate& t,
                const ContactOptions& o) {
    const int feet = static_cast<int>(c.feet.size());
    const auto p = all_positions(solved);
    if (targets.bridged.size() != targets.positions.size()) targets.bridged.assign(targets.positions.size(), 0);
    const bool shaped = targets.shapes.size() == targets.positions.size();
    for (int k = 0; k < feet; ++k) {
        const int a = c.ankle[k], toe = c.toe[k];
        // The ankle: held at its stance run's mean place, never below its floor level.
        for_each_stance_run(c, k, [&](int f, int e) {
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (int i = f; i < e; ++i) mean += p[i][a];
            mean /= e - f;
            // The held place is the mean of the run: as sure as all its frames together.
            Eigen::Matrix3d held_shape = Eigen::Matrix3d::Zero();
            if (shaped)
                for (int i = f; i < e; ++i) held_shape += targets.shapes[static_cast<std::size_t>(i) * targets.joints + a];
            for (int i = f; i < e; ++i) {
                Eigen::Vector3d& target = targets.at(i, a);
                const double y = target.allFinite() ? target.y() : p[i][a].y();
                target = Eigen::Vector3d(mean.x(), std::max(y, c.floor_m[k]), mean.z());
                const std::size_t at = static_cast<std::size_t>(i) * targets.joints + a;
                targets.bridged[at] = 0;
                if (shaped) targets.shapes[at] = held_shape;
            }
        });
        for (int f = 0; f < c.frames; ++f) {
            Eigen::Vector3d& target = targets.at(f, a);
            if (target.allFinite()) target.y() = std::max(target.y(), c.floor_m[k]);
        }
        // A toe without a marker: a target from the foot's plane.
        if (toe < 0 || targets.targeted(toe) || solved.skeleton.joints[toe].parent != a) continue;
        const Eigen::Vector3d rest = solved.skeleton.joints[toe].offset;  // in the ankle's rest frame
        const int shin = solved.skeleton.joints[a].parent;
        targets.weights[toe] = o.toe_weight;
        targets.sources[toe] = "foot plane";
        std::vector<Eigen::Vector3d> toe_track(c.frames);
        std::vector<double> heading(c.frames, 0.0);
        for (int f = 0; f < c.frames; ++f) {
            // The foot's frame: up along the shin (knee over ankle, which the targets fix), facing
            // the pelvis's way. Not the shin's own rotation: with the knee nearly straight its
            // twist about the leg is hardly fixed and may spin the foot around from frame to frame.
            const Eigen::Vector3d up =
                shin >= 0 ? Eigen::Vector3d((p[f][shin] - p[f][a]).normalized()) : Eigen::Vector3d(Eigen::Vector3d::UnitY());
            const Eigen::Vector3d facing = solved.rotation(f, 0).toRotationMatrix() * Eigen::Vector3d::UnitZ();  // the root's
            Eigen::Vector3d forward = facing - facing.dot(up) * up;
            if (forward.norm() < 1e-6) forward = Eigen::Vector3d::UnitZ() - up.z() * up;
            forward.normalize();
            Eigen::Matrix3d R_foot;
            R_foot.col(0) = up.cross(forward), R_foot.col(1) = up, R_foot.col(2) = forward;
            heading[f] = std::atan2(facing.x(), facing.z());
            const Eigen::Vector3d ankle = targets.has(f, a) ? targets.at(f, a) : p[f][a];
            toe_track[f] = ankle + R_foot * rest;  // swing: square to the shin
        }
        // Stance: flat and still, the foot turned to the run's mean heading from the held ankle.
        for_each_stance_run(c, k, [&](int f, int e) {
            Eigen::Vector2d sum = Eigen::Vector2d::Zero();
            for (int i = f; i < e; ++i) sum += Eigen::Vector2d(std::cos(heading[i]), std::sin(heading[i]));
            const double yaw = std::atan2(sum.y(), sum.x());
            for (int i = f; i < e; ++i) {
                const Eigen::Vector3d ankle = targets.has(i, a) ? targets.at(i, a) : p[i][a];
                toe_track[i] = ankle + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * rest;
            }
        });
        for (auto& toe_target : toe_track) toe_target.y() = std::max(toe_target.y(), o.floor_y + o.toe_clearance);
        // Swing frames next to a stance run blended over about 0.1 s, so the toe eases between
        // following the shin and lying flat instead of snapping at heel strike and toe-off; the
        // stance frames themselves stay still.
        const int half = std::max(1, static_cast<int>(std::lround(0.05 * solved.rate)));
        for (int f = 0; f < c.frames; ++f) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            int n = 0;
            if (c.in_stance(f, k)) {
                sum = toe_track[f], n = 1;
            } else {
                for (int i = std::max(0, f - half); i <= std::min(c.frames - 1, f + half); ++i) sum += toe_track[i], ++n;
            }
            targets.at(f, toe) = sum / n;
            targets.bridged[static_cast<std::size_t>(f) * targets.joints + toe] = 0;
            // As sure as the ankle it hangs from, in the same directions: a toe made up from the
            // foot's plane turns the foot, it must not outweigh the ankle's own (stereo-weak) depth.
            if (shaped)
                targets.shapes[static_cast<std::size_t>(f) * targets.joints + toe] = targets.shapes[static_cast<std::size_t>(f) * targets.joints + a];
        }
    }
    (void)t;
}

void write_contacts_csv(const FootContacts& c, double rate, int first_frame, const std::filesystem::path& path) {
    std::string out = "frame,time";
    for (const auto& foot : c.feet) out += "," + foot + "_contact";
    out += "\n";
    char buf[64];
    for (int f = 0; f < c.frames; ++f) {
        std::snprintf(buf, sizeof buf, "%d,%.9g", first_frame + f, rate > 0 ? f / rate : 0.0);
        out += buf;
        for (std::size_t k = 0; k < c.feet.size(); ++k) out += c.in_stance(f, static_cast<int>(k)) ? ",1" : ",0";
        out += "\n";
    }
    write_file_atomically(path, out);
}

}  // namespace huecap
