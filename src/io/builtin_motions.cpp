#include "huecap/io/builtin_motions.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/error.hpp"

namespace huecap {

namespace {

struct JointSpec {
    const char* name;
    const char* parent;
    Eigen::Vector3d offset;
    bool end_site;
    Eigen::Vector3d end;
};

// Kept equal to skeletons/paper15.skeleton.json (a test compares them).
const JointSpec kPaper15[] = {
    {"pelvis", nullptr, {0, 0.987, 0}, false, {}},
    {"l_hip", "pelvis", {0.09, -0.06, 0}, false, {}},
    {"l_knee", "l_hip", {0, -0.429, 0}, false, {}},
    {"l_ankle", "l_knee", {0, -0.43, 0}, false, {}},
    {"l_toe", "l_ankle", {0, -0.05, 0.14}, true, {0, 0, 0.05}},
    {"r_hip", "pelvis", {-0.09, -0.06, 0}, false, {}},
    {"r_knee", "r_hip", {0, -0.429, 0}, false, {}},
    {"r_ankle", "r_knee", {0, -0.43, 0}, false, {}},
    {"r_toe", "r_ankle", {0, -0.05, 0.14}, true, {0, 0, 0.05}},
    {"chest", "pelvis", {0, 0.263, 0}, false, {}},
    {"neck", "chest", {0, 0.21, 0}, false, {}},
    {"head", "neck", {0, 0.16, 0}, true, {0, 0.13, 0}},
    {"l_shoulder", "chest", {0.19, 0.18, 0}, false, {}},
    {"l_elbow", "l_shoulder", {0.30, 0, 0}, false, {}},
    {"l_wrist", "l_elbow", {0.255, 0, 0}, true, {0.09, 0, 0}},
    {"r_shoulder", "chest", {-0.19, 0.18, 0}, false, {}},
    {"r_elbow", "r_shoulder", {-0.30, 0, 0}, false, {}},
    {"r_wrist", "r_elbow", {-0.255, 0, 0}, true, {-0.09, 0, 0}},
};

constexpr double kDeg = M_PI / 180.0;
constexpr double kTwoPi = 2.0 * M_PI;

Eigen::Quaterniond rx(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitX())); }
Eigen::Quaterniond ry(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitY())); }
Eigen::Quaterniond rz(double deg) { return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ())); }

// A bump of height 1 at phase `centre` on the unit circle of phases.
double bump(double phase, double centre, double width) {
    double d = std::fmod(phase - centre + 10.5, 1.0) - 0.5;
    return std::exp(-(d / width) * (d / width));
}

struct Indices {
    int pelvis, l_hip, l_knee, l_ankle, r_hip, r_knee, r_ankle, chest, neck, head, l_shoulder,
        l_elbow, r_shoulder, r_elbow;
    explicit Indices(const Skeleton& s)
        : pelvis(s.find("pelvis")), l_hip(s.find("l_hip")), l_knee(s.find("l_knee")),
          l_ankle(s.find("l_ankle")), r_hip(s.find("r_hip")), r_knee(s.find("r_knee")),
          r_ankle(s.find("r_ankle")), chest(s.find("chest")), neck(s.find("neck")),
          head(s.find("head")), l_shoulder(s.find("l_shoulder")), l_elbow(s.find("l_elbow")),
          r_shoulder(s.find("r_shoulder")), r_elbow(s.find("r_elbow")) {}
};

Clip empty_clip(const BuiltinMotionOptions& options, double default_duration) {
    if (!(options.rate > 0) || !std::isfinite(options.rate))
        throw Error("built-in motion: the frame rate must be positive");
    const double duration = options.duration_s > 0 ? options.duration_s : default_duration;
    Clip clip;
    clip.skeleton = paper15_skeleton();
    clip.rate = options.rate;
    clip.first_frame = 1;
    clip.resize(std::max(1, static_cast<int>(std::lround(duration * options.rate))));
    return clip;
}

// Sole points of a foot in the ankle's frame: heel and toe tip.
const Eigen::Vector3d kHeel(0, -0.05, -0.05);
const Eigen::Vector3d kToeTip(0, -0.05, 0.19);
constexpr double kSoleHeight = 0.018;  // sole points above the floor when the foot is flat

// World heights of both feet's sole points in frame f; returns the lowest, and each foot's.
void sole_points(const Clip& clip, int f, int l_ankle, int r_ankle, Eigen::Vector3d& left,
                 Eigen::Vector3d& right, std::vector<Eigen::Isometry3d>& t) {
    world_transforms(clip, f, t);
    auto lowest = [&](int ankle) {
        const Eigen::Vector3d a = t[ankle] * kHeel, b = t[ankle] * kToeTip;
        return a.y() < b.y() ? a : b;
    };
    left = lowest(l_ankle);
    right = lowest(r_ankle);
}

}  // namespace

Skeleton paper15_skeleton() {
    Skeleton s;
    for (const JointSpec& spec : kPaper15) {
        Joint j;
        j.name = spec.name;
        j.parent = spec.parent ? s.find(spec.parent) : kNoParent;
        j.offset = spec.offset;
        j.channels = default_channels(j.parent == kNoParent);
        if (spec.end_site) j.end_site = spec.end;
        s.joints.push_back(j);
    }
    s.validate();
    return s;
}

Clip builtin_walk(const BuiltinMotionOptions& options) {
    Clip clip = empty_clip(options, 3.0);
    const Indices j(clip.skeleton);
    constexpr double period = 1.1;  // s per gait cycle (two steps)
    for (int f = 0; f < clip.frame_count(); ++f) {
        const double t = f / clip.rate;
        const double phase[2] = {std::fmod(t / period, 1.0), std::fmod(t / period + 0.5, 1.0)};
        const int hip[2] = {j.l_hip, j.r_hip}, knee[2] = {j.l_knee, j.r_knee},
                  ankle[2] = {j.l_ankle, j.r_ankle};
        double flexion[2];
        for (int side = 0; side < 2; ++side) {
            const double p = phase[side];  // 0 = heel strike of this leg
            // Hip flexion about +29 deg at heel strike to -10 deg at toe-off; knee loading bump
            // at 15 %, swing peak of about 60 deg at 72 %; ankle keeps the foot flat in stance,
            // pushes off at 60 % and lifts the toe for heel strike.
            const double hip_flex = 10.0 + 20.0 * std::cos(kTwoPi * (p - 0.05));
            const double knee_flex = 4.0 + 13.0 * bump(p, 0.15, 0.07) + 56.0 * bump(p, 0.72, 0.11);
            const double push = 22.0 * bump(p, 0.6, 0.07) - 8.0 * bump(p, 0.98, 0.05);
            clip.rotation(f, hip[side]) = rx(-hip_flex) * rz(side == 0 ? 2.0 : -2.0);
            clip.rotation(f, knee[side]) = rx(knee_flex);
            clip.rotation(f, ankle[side]) = rx(hip_flex - knee_flex + push);
            flexion[side] = hip_flex;
        }
        const double swing = std::sin(kTwoPi * phase[0]);  // + while the left leg swings forward
        clip.rotation(f, j.pelvis) = ry(-5.0 * swing) * rx(3.0);
        clip.rotation(f, j.chest) = ry(8.0 * swing) * rx(2.0);
        clip.rotation(f, j.neck) = ry(-3.0 * swing) * rx(-2.0);
        clip.rotation(f, j.head) = rx(-3.0 + 2.0 * std::cos(2.0 * kTwoPi * phase[0]));
        // Arms swing against the opposite leg.
        const double l_arm = -18.0 * (flexion[1] - 10.0) / 20.0;
        const double r_arm = -18.0 * (flexion[0] - 10.0) / 20.0;
        clip.rotation(f, j.l_shoulder) = rx(l_arm) * rz(-80.0);
        clip.rotation(f, j.r_shoulder) = rx(r_arm) * rz(80.0);
        clip.rotation(f, j.l_elbow) = Eigen::Quaterniond(
            Eigen::AngleAxisd((18.0 - 0.6 * l_arm) * kDeg, -Eigen::Vector3d::UnitY()));
        clip.rotation(f, j.r_elbow) = Eigen::Quaterniond(
            Eigen::AngleAxisd((18.0 - 0.6 * r_arm) * kDeg, Eigen::Vector3d::UnitY()));
    }
    // Root: lifted so the lower sole touches the floor, advanced by the stance foot's backward
    // motion so that it stays planted.
    std::vector<Eigen::Isometry3d> t;
    Eigen::Vector3d left, right, prev_left, prev_right;
    double z = 0.0;
    for (int f = 0; f < clip.frame_count(); ++f) {
        clip.translation(f, j.pelvis) = Eigen::Vector3d(0, 0, 0);
        sole_points(clip, f, j.l_ankle, j.r_ankle, left, right, t);
        const bool left_stance = left.y() < right.y();
        if (f > 0) z -= left_stance ? left.z() - prev_left.z() : right.z() - prev_right.z();
        prev_left = left;
        prev_right = right;
        const double sway = 0.02 * std::sin(kTwoPi * std::fmod(f / clip.rate / 1.1, 1.0));
        clip.translation(f, j.pelvis) =
            Eigen::Vector3d(sway, kSoleHeight - std::min(left.y(), right.y()), z);
    }
    return clip;
}

Clip builtin_squat(const BuiltinMotionOptions& options) {
    Clip clip = empty_clip(options, 4.0);
    const Indices j(clip.skeleton);
    constexpr double period = 2.0;
    std::vector<Eigen::Isometry3d> t;
    for (int f = 0; f < clip.frame_count(); ++f) {
        const double time = f / clip.rate;
        const double depth = 0.5 - 0.5 * std::cos(kTwoPi * time / period);  // 0 standing, 1 down
        const double knee = 100.0 * depth, hip = 0.5 * knee;
        for (int side = 0; side < 2; ++side) {
            const double splay = side == 0 ? 1.0 : -1.0;
            clip.rotation(f, side == 0 ? j.l_hip : j.r_hip) = rx(-hip) * rz(splay * 4.0);
            clip.rotation(f, side == 0 ? j.l_knee : j.r_knee) = rx(knee);
            clip.rotation(f, side == 0 ? j.l_ankle : j.r_ankle) = rx(hip - knee);
        }
        clip.rotation(f, j.chest) = rx(30.0 * depth);
        clip.rotation(f, j.head) = rx(-15.0 * depth);
        clip.rotation(f, j.l_shoulder) = rx(-75.0 * depth) * rz(-82.0 + 6.0 * depth);
        clip.rotation(f, j.r_shoulder) = rx(-75.0 * depth) * rz(82.0 - 6.0 * depth);
        clip.rotation(f, j.l_elbow) = Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDeg, -Eigen::Vector3d::UnitY()));
        clip.rotation(f, j.r_elbow) = Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY()));
        clip.translation(f, j.pelvis) = Eigen::Vector3d::Zero();
        Eigen::Vector3d left, right;
        sole_points(clip, f, j.l_ankle, j.r_ankle, left, right, t);
        clip.translation(f, j.pelvis) = Eigen::Vector3d(0, kSoleHeight - std::min(left.y(), right.y()), 0);
    }
    return clip;
}

std::vector<std::string> builtin_motion_names() { return {"walk", "squat"}; }

Clip builtin_motion(const std::string& name, const BuiltinMotionOptions& options) {
    if (name == "walk") return builtin_walk(options);
    if (name == "squat") return builtin_squat(options);
    std::string known;
    for (const auto& n : builtin_motion_names()) known += (known.empty() ? "" : ", ") + std::string(kBuiltinPrefix) + n;
    throw Error("unknown built-in motion '" + name + "' (built-in motions: " + known + ")");
}

bool is_builtin_motion_spec(const std::string& spec) {
    return spec.rfind(kBuiltinPrefix, 0) == 0;
}

Clip builtin_motion_from_spec(const std::string& spec, const BuiltinMotionOptions& options) {
    if (!is_builtin_motion_spec(spec)) throw Error("'" + spec + "' is not a built-in motion (builtin:NAME)");
    return builtin_motion(spec.substr(std::string(kBuiltinPrefix).size()), options);
}

}  // namespace huecap
