#include "huecap/import/retarget.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <functional>

#include "huecap/error.hpp"

namespace huecap {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

struct DirectionPair {
    Vector3d target, source;  // unit rest bone directions
};

// Rest bone directions from target joint j towards its nearest paired descendants, with the
// source's for the same bones. A zero-length bone on either side (CMU's LHipJoint sits on the
// hips) is skipped in favour of the paired joints below it.
std::vector<DirectionPair> rest_directions(int j, const Skeleton& target, const std::vector<Vector3d>& pt,
                                           const std::vector<Vector3d>& ps, const std::vector<int>& source_of,
                                           const std::vector<std::vector<int>>& children, double tiny) {
    std::vector<DirectionPair> out;
    const int sj = source_of[j];
    std::function<void(int)> visit = [&](int c) {
        if (source_of[c] >= 0) {
            const Vector3d u = pt[c] - pt[j], v = ps[source_of[c]] - ps[sj];
            if (u.norm() > tiny && v.norm() > tiny) {
                out.push_back({u.normalized(), v.normalized()});
                return;
            }
        }
        for (int g : children[c]) visit(g);
    };
    for (int c : children[j]) visit(c);
    (void)target;
    return out;
}

// The rotation A with A * target ~ source for all pairs (Kabsch); the shortest arc for one pair.
Quaterniond align_rest(const std::vector<DirectionPair>& pairs) {
    if (pairs.empty()) return Quaterniond::Identity();
    if (pairs.size() > 1) {
        Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
        for (const auto& p : pairs) h += p.source * p.target.transpose();
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const auto s = svd.singularValues();
        if (s(1) > 1e-6 * s(0)) {  // not all along one line
            Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
            d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
            return Quaterniond(svd.matrixU() * d * svd.matrixV().transpose()).normalized();
        }
    }
    return Quaterniond::FromTwoVectors(pairs[0].target, pairs[0].source);
}

double leg_length(const std::vector<Vector3d>& p, const JointPairing& pairing, bool source_side) {
    double total = 0;
    int sides = 0;
    for (const char* side : {"l_", "r_"}) {
        auto get = [&](const char* part) {
            auto it = pairing.canonical.find(std::string(side) + part);
            if (it == pairing.canonical.end()) return -1;
            return source_side ? it->second.first : it->second.second;
        };
        const int hip = get("hip"), knee = get("knee"), ankle = get("ankle");
        if (hip < 0 || knee < 0 || ankle < 0) continue;
        total += (p[knee] - p[hip]).norm() + (p[ankle] - p[knee]).norm();
        ++sides;
    }
    return sides ? total / sides : 0.0;
}

// The height the feet rest on most: among the lower half of the per-frame lowest foot heights,
// the middle of the densest window `window` wide. In a walk that is flat-foot stance, not the
// brief toe-offs and heel strikes below or above it; a jump's standing frames likewise.
double contact_height(std::vector<double> lowest, double window) {
    std::sort(lowest.begin(), lowest.end());
    const std::size_t half = (lowest.size() + 1) / 2;
    std::size_t best_begin = 0, best_count = 0;
    for (std::size_t b = 0, e = 0; b < half; ++b) {
        while (e < lowest.size() && lowest[e] <= lowest[b] + window) ++e;
        if (e - b > best_count) best_begin = b, best_count = e - b;
    }
    return lowest[best_begin + best_count / 2];
}

}  // namespace

Clip retarget(const Clip& source, const Skeleton& target, const JointPairing& pairing,
              const RetargetOptions& options, RetargetReport* report) {
    const int nt = target.joint_count(), ns = source.joint_count();
    if (nt == 0 || ns == 0) throw Error("retarget: empty skeleton");
    if (static_cast<int>(pairing.source_of_target.size()) != nt)
        throw Error("retarget: the joint pairing was made for another rig");
    if (pairing.mapped_count() == 0) throw Error("retarget: no joint of the rig is paired with the motion's joints");
    const std::vector<int>& source_of = pairing.source_of_target;
    for (int s : source_of)
        if (s >= ns) throw Error("retarget: the joint pairing was made for another motion");

    const auto pt = target.rest_positions();
    const auto ps = source.skeleton.rest_positions();
    std::vector<std::vector<int>> children(nt);
    for (int j = 1; j < nt; ++j) children[target.joints[j].parent].push_back(j);
    const double tiny = 1e-6 * std::max({target.rest_height(), source.skeleton.rest_height(), 1e-9});

    // Rest alignment per paired joint; a leaf inherits its nearest paired ancestor's.
    std::vector<bool> is_foot(nt, false);
    for (const char* name : {"l_ankle", "l_toe", "r_ankle", "r_toe"})
        if (auto it = pairing.canonical.find(name); it != pairing.canonical.end()) is_foot[it->second.second] = true;
    std::vector<Quaterniond> align(nt, Quaterniond::Identity());
    for (int j = 0; j < nt; ++j) {
        if (source_of[j] < 0) continue;
        auto dirs = rest_directions(j, target, pt, ps, source_of, children, tiny);
        if (is_foot[j]) {
            // Both rests stand with the feet flat on the floor: a foot's slope from ankle to toe is
            // the rig's build, not its pose, so feet are aligned by heading only.
            std::vector<DirectionPair> flat;
            for (auto d : dirs) {
                d.target.y() = d.source.y() = 0;
                if (d.target.norm() > 1e-3 && d.source.norm() > 1e-3)
                    flat.push_back({d.target.normalized(), d.source.normalized()});
            }
            dirs = flat;
        }
        if (!dirs.empty()) {
            align[j] = align_rest(dirs);
        } else {
            for (int a = target.joints[j].parent; a != kNoParent; a = target.joints[a].parent)
                if (source_of[a] >= 0) {
                    align[j] = align[a];
                    break;
                }
        }
    }

    // The joint that carries the root translation on each side.
    int root_t = 0, root_s = source_of[0];
    if (auto it = pairing.canonical.find("pelvis"); it != pairing.canonical.end()) {
        root_s = it->second.first;
        root_t = it->second.second;
    } else if (root_s < 0) {
        root_s = 0;
    }
    double scale = 1.0;
    const double ls = leg_length(ps, pairing, true), lt = leg_length(pt, pairing, false);
    if (ls > tiny && lt > tiny) scale = lt / ls;
    else if (source.skeleton.rest_height() > tiny && target.rest_height() > tiny)
        scale = target.rest_height() / source.skeleton.rest_height();

    Clip out;
    out.skeleton = target;
    for (int j = 0; j < nt; ++j) out.skeleton.joints[j].channels = default_channels(j == 0 || j == root_t);
    out.rate = source.rate;
    out.first_frame = source.first_frame;
    const int frames = source.frame_count();
    out.resize(frames);

    // The root translation is carried where the legs hang from: the midpoint of the hip joints
    // when both are paired (pelvis builds differ: CMU's hip joints sit 9 cm below its pelvis
    // joint, a Mixamo rig's 5 cm), the root-motion joint itself otherwise.
    std::vector<std::pair<int, int>> hips;
    for (const char* name : {"l_hip", "r_hip"})
        if (auto it = pairing.canonical.find(name); it != pairing.canonical.end()) hips.push_back(it->second);
    if (hips.size() != 2) hips = {{root_s, root_t}};
    auto centre = [&](const std::vector<Vector3d>& p, bool source_side) {
        Vector3d c = Vector3d::Zero();
        for (const auto& h : hips) c += p[source_side ? h.first : h.second];
        return Vector3d(c / static_cast<double>(hips.size()));
    };
    const Vector3d centre_s = centre(ps, true), centre_t = centre(pt, false);
    const Vector3d root_from_centre = pt[root_t] - centre_t;  // target rest, world axes

    // Legs whose hip, knee and ankle are all paired get the two-bone foot placement.
    struct Leg {
        int hip, knee, ankle, source_hip, source_ankle;
    };
    std::vector<Leg> legs;
    if (options.place_feet)
        for (const char* side : {"l_", "r_"}) {
            auto get = [&](const char* part) { return pairing.canonical.find(std::string(side) + part); };
            auto h = get("hip"), k = get("knee"), a = get("ankle");
            if (h == pairing.canonical.end() || k == pairing.canonical.end() || a == pairing.canonical.end()) continue;
            legs.push_back({h->second.second, k->second.second, a->second.second, h->second.first, a->second.first});
        }

    std::vector<Eigen::Isometry3d> sw;
    std::vector<Quaterniond> qt(nt);
    std::vector<Vector3d> wp(nt), sp(ns);
    auto forward = [&](const Vector3d& root_goal) {  // world positions from qt
        for (int j = 0; j < nt; ++j) {
            const int parent = target.joints[j].parent;
            if (j == root_t) wp[j] = root_goal;
            else if (parent == kNoParent) wp[j] = target.joints[j].offset;
            else wp[j] = wp[parent] + qt[parent] * target.joints[j].offset;
        }
    };
    auto fill = [&](double floor_offset) {
        for (int f = 0; f < frames; ++f) {
            world_transforms(source, f, sw);
            for (int j = 0; j < ns; ++j) sp[j] = sw[j].translation();
            const Vector3d centre_now = centre(sp, true);
            Vector3d centre_goal = centre_t + scale * (centre_now - centre_s);
            centre_goal.y() += floor_offset;
            for (int j = 0; j < nt; ++j) {
                const int parent = target.joints[j].parent;
                const Quaterniond up = parent == kNoParent ? Quaterniond::Identity() : qt[parent];
                qt[j] = source_of[j] >= 0 ? (Quaterniond(sw[source_of[j]].rotation()) * align[j]).normalized() : up;
            }
            const Vector3d root_goal = centre_goal + qt[root_t] * root_from_centre;
            if (!legs.empty()) {
                forward(root_goal);
                for (const Leg& leg : legs) {
                    // Goal: the source's ankle relative to its hip joint, scaled.
                    const Vector3d goal = wp[leg.hip] + scale * (sp[leg.source_ankle] - sp[leg.source_hip]);
                    const Vector3d h = wp[leg.hip], k = wp[leg.knee], a = wp[leg.ankle];
                    const double l1 = (k - h).norm(), l2 = (a - k).norm();
                    Vector3d to_goal = goal - h;
                    if (l1 < tiny || l2 < tiny || to_goal.norm() < tiny) continue;
                    const double d = std::clamp(to_goal.norm(), std::abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6);
                    const Vector3d u = to_goal.normalized();
                    Vector3d v = (k - h) - (k - h).dot(u) * u;  // keep the knee's bending plane
                    if (v.norm() < 1e-9 * l1) continue;
                    v.normalize();
                    const double cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0);
                    const Vector3d knee_goal = h + l1 * (cos_a * u + std::sqrt(1 - cos_a * cos_a) * v);
                    const Quaterniond turn_hip = Quaterniond::FromTwoVectors(k - h, knee_goal - h);
                    const Quaterniond turn_knee =
                        Quaterniond::FromTwoVectors(turn_hip * (a - k), h + d * u - knee_goal);
                    qt[leg.hip] = (turn_hip * qt[leg.hip]).normalized();
                    qt[leg.knee] = (turn_knee * turn_hip * qt[leg.knee]).normalized();
                    // Unpaired joints inside the leg (twist bones) turn with their parents.
                    for (int j = leg.hip + 1; j < nt; ++j)
                        if (source_of[j] < 0 && j != leg.knee) {
                            for (int p = target.joints[j].parent; p != kNoParent; p = target.joints[p].parent)
                                if (p == leg.hip) {
                                    qt[j] = qt[target.joints[j].parent];
                                    break;
                                }
                        }
                }
            }
            for (int j = 0; j < nt; ++j) {
                const int parent = target.joints[j].parent;
                const Quaterniond up = parent == kNoParent ? Quaterniond::Identity() : qt[parent];
                Quaterniond local = up.conjugate() * qt[j];
                if (f > 0) local = same_hemisphere(local, out.rotation(f - 1, j));
                out.rotation(f, j) = local.normalized();
                Vector3d& t = out.translation(f, j);
                if (j == root_t) t = parent == kNoParent ? root_goal : Vector3d(up.conjugate() * (root_goal - wp[parent]));
                wp[j] = parent == kNoParent ? t : Vector3d(wp[parent] + up * t);
            }
        }
    };
    fill(0.0);

    double floor_offset = 0.0;
    if (options.align_floor && frames > 0) {
        std::vector<int> feet;
        for (const char* name : {"l_ankle", "l_toe", "r_ankle", "r_toe"})
            if (auto it = pairing.canonical.find(name); it != pairing.canonical.end()) feet.push_back(it->second.second);
        if (!feet.empty()) {
            double rest_low = INFINITY;
            for (int j : feet) rest_low = std::min(rest_low, pt[j].y());
            std::vector<double> lowest(frames);
            for (int f = 0; f < frames; ++f) {
                const auto p = world_positions(out, f);
                lowest[f] = INFINITY;
                for (int j : feet) lowest[f] = std::min(lowest[f], p[j].y());
            }
            floor_offset = rest_low - contact_height(lowest, 0.02 * (lt > tiny ? lt : target.rest_height()));
            fill(floor_offset);
        }
    }

    if (report) {
        report->source_scheme = pairing.source_scheme;
        report->target_scheme = pairing.target_scheme;
        report->mapped = pairing.mapped_count();
        report->unmapped.clear();
        for (int j = 0; j < nt; ++j)
            if (source_of[j] < 0) report->unmapped.push_back(target.joints[j].name);
        report->scale = scale;
        report->floor_offset = floor_offset;
    }
    return out;
}

}  // namespace huecap
