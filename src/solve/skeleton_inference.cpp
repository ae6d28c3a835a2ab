#include "huecap/solve/skeleton_inference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "huecap/error.hpp"
#include "huecap/solve/joint_targets.hpp"

namespace huecap {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitY();

// A point fixed in a segment, per frame (NaN where the segment is not seen).
std::vector<Eigen::Vector3d> track_point(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Vector3d& local) {
    std::vector<Eigen::Vector3d> out(poses.size());
    for (std::size_t f = 0; f < poses.size(); ++f)
        out[f] = pose_valid(poses[f]) ? Eigen::Vector3d(poses[f] * local)
                                      : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    return out;
}

Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3d>& track) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& p : track)
        if (p.allFinite()) s += p, ++n;
    return n ? Eigen::Vector3d(s / n) : Eigen::Vector3d::Zero();
}

// The three members spanning the largest triangle in the mean shape: the cluster frame's markers.
std::vector<int> frame_markers(const std::vector<int>& members, const std::vector<Eigen::Vector3d>& shape) {
    double best = -1;
    std::vector<int> out{members[0], members[1], members[2]};
    const std::size_t n = members.size();
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
            for (std::size_t c = b + 1; c < n; ++c) {
                const double area = (shape[b] - shape[a]).cross(shape[c] - shape[a]).norm();
                if (area > best) best = area, out = {members[a], members[b], members[c]};
            }
    return out;
}

struct Node {
    std::string name;
    int segment = -1;            // the segment the joint moves (its target's cluster)
    int parent = -1;             // node index
    std::vector<Eigen::Vector3d> track;  // world position per frame
};

}  // namespace

InferredSkeleton infer_skeleton(const MarkerSequence& markers, const RigidSegmentOptions& options) {
    InferredSkeleton out;
    out.segments = find_rigid_segments(markers, options);
    const RigidSegments& segs = out.segments;
    const int S = static_cast<int>(segs.members.size());
    for (int k : segs.unused) out.unused_markers.push_back(markers.names[k]);
    if (S < 2)
        throw Error("cannot infer a skeleton: the markers form " + std::to_string(S) +
                    " rigid segment(s) of three or more markers; at least two are needed (give --markerset)");
    const auto poses = segment_poses(markers, segs);

    // Joint fits between every pair; the tree of least total rms (Prim), from segment 0.
    std::vector<std::vector<JointCentreFit>> fits(S, std::vector<JointCentreFit>(S));
    std::vector<double> cost(static_cast<std::size_t>(S) * S, kInf);
    for (int a = 0; a < S; ++a)
        for (int b = a + 1; b < S; ++b) {
            fits[a][b] = fit_joint_centre(poses[a], poses[b]);
            JointCentreFit& f = fits[a][b];
            fits[b][a] = {f.in_b, f.in_a, f.rms_m, f.frames, f.hinge_ratio, f.in_b.normalized()};
            // A centre far outside both segments is no joint of theirs.
            const bool near = f.in_a.norm() < 0.6 && f.in_b.norm() < 0.6;
            if (f.frames >= 10 && near) cost[static_cast<std::size_t>(a) * S + b] = cost[static_cast<std::size_t>(b) * S + a] = f.rms_m;
        }
    std::vector<int> link(S, -1);
    std::vector<char> in_tree(S, 0);
    std::vector<double> best(S, kInf);
    std::vector<std::vector<int>> adjacent(S);
    best[0] = 0;
    for (int it = 0; it < S; ++it) {
        int u = -1;
        for (int s = 0; s < S; ++s)
            if (!in_tree[s] && (u < 0 || best[s] < best[u])) u = s;
        if (!(best[u] < kInf)) break;  // the rest cannot be joined
        in_tree[u] = 1;
        if (link[u] >= 0) adjacent[u].push_back(link[u]), adjacent[link[u]].push_back(u);
        for (int s = 0; s < S; ++s)
            if (!in_tree[s] && cost[static_cast<std::size_t>(u) * S + s] < best[s]) best[s] = cost[static_cast<std::size_t>(u) * S + s], link[s] = u;
    }
    // Root: the segment that parts the most floor-reaching limbs (the pelvis between two legs),
    // then the tree's centre (fewest hops to the farthest segment), then the higher one.
    // Geometry for the roles is read in one reference frame (the first seeing the most segments):
    // means over a take that turns would blur every direction.
    int reference = 0, reference_seen = -1;
    for (int f = 0; f < markers.frame_count(); ++f) {
        int seen = 0;
        for (int s = 0; s < S; ++s) seen += pose_valid(poses[s][f]);
        if (seen > reference_seen) reference_seen = seen, reference = f;
    }
    auto at_reference = [&](const std::vector<Eigen::Vector3d>& track) {
        return track[reference].allFinite() ? track[reference] : mean_of(track);
    };
    std::vector<Eigen::Vector3d> centre(S);
    for (int s = 0; s < S; ++s) centre[s] = at_reference(track_point(poses[s], Eigen::Vector3d::Zero()));
    double floor_height = kInf;
    for (int s = 0; s < S; ++s)
        if (in_tree[s]) floor_height = std::min(floor_height, centre[s].dot(kUp));
    auto hops_from = [&](int start) {
        std::vector<int> d(S, -1);
        std::vector<int> queue{start};
        d[start] = 0;
        for (std::size_t i = 0; i < queue.size(); ++i)
            for (int v : adjacent[queue[i]])
                if (d[v] < 0) d[v] = d[queue[i]] + 1, queue.push_back(v);
        return d;
    };
    int root = -1, root_limbs = -1, root_ecc = 1 << 30;
    for (int s = 0; s < S; ++s) {
        if (!in_tree[s]) continue;
        const auto d = hops_from(s);
        const int ecc = *std::max_element(d.begin(), d.end());
        int limbs = 0;
        for (int v : adjacent[s]) {  // the branch through v: the segments closer to v than to s
            bool reaches = false;
            for (int w = 0; w < S; ++w)
                if (in_tree[w] && hops_from(v)[w] < d[w] && centre[w].dot(kUp) < floor_height + 0.15) reaches = true;
            limbs += reaches;
        }
        const bool better = root < 0 || limbs > root_limbs || (limbs == root_limbs && ecc < root_ecc) ||
                            (limbs == root_limbs && ecc == root_ecc && centre[s].dot(kUp) > centre[root].dot(kUp));
        if (better) root = s, root_limbs = limbs, root_ecc = ecc;
    }
    out.segment_parent.assign(S, -1);
    out.joint_fits.assign(S, {});
    std::vector<int> order;  // segments from the root, parents first
    {
        std::vector<char> seen(S, 0);
        std::function<void(int)> visit = [&](int s) {
            seen[s] = 1;
            order.push_back(s);
            std::vector<int> next;
            for (int v : adjacent[s])
                if (!seen[v]) next.push_back(v);
            std::sort(next.begin(), next.end());
            for (int v : next) {
                out.segment_parent[v] = s;
                out.joint_fits[v] = fits[s][v];
                visit(v);
            }
        };
        visit(root);
    }
    for (int s = 0; s < S; ++s)
        if (!in_tree[s])
            for (int k : segs.members[s]) out.unused_markers.push_back(markers.names[k]);
    std::vector<std::vector<int>> children(S);
    for (int s : order)
        if (out.segment_parent[s] >= 0) children[out.segment_parent[s]].push_back(s);

    // Joint tracks: each segment's proximal joint (both sides' predictions averaged), the root's
    // joint at the mean of its children's joints in its frame, a leaf's end at its markers' centre.
    std::vector<std::vector<Eigen::Vector3d>> joint_track(S);
    for (int s : order) {
        const int p = out.segment_parent[s];
        if (p < 0) continue;
        const auto from_parent = track_point(poses[p], out.joint_fits[s].in_a);
        const auto from_self = track_point(poses[s], out.joint_fits[s].in_b);
        joint_track[s].resize(from_self.size());
        for (std::size_t f = 0; f < from_self.size(); ++f) {
            const bool a = from_parent[f].allFinite(), b = from_self[f].allFinite();
            joint_track[s][f] = a && b ? Eigen::Vector3d(0.5 * (from_parent[f] + from_self[f])) : b ? from_self[f] : from_parent[f];
        }
    }
    {
        Eigen::Vector3d local = Eigen::Vector3d::Zero();
        for (int c : children[root]) local += out.joint_fits[c].in_a;
        if (!children[root].empty()) local /= static_cast<double>(children[root].size());
        joint_track[root] = track_point(poses[root], local);
    }
    std::vector<Eigen::Vector3d> joint_mean(S);
    for (int s : order) joint_mean[s] = at_reference(joint_track[s]);

    // Body roles. Legs: chains from the root whose farthest segment lies well below it.
    auto subtree_low = [&](int s) {
        double low = centre[s].dot(kUp);
        std::function<void(int)> walk = [&](int v) {
            low = std::min(low, centre[v].dot(kUp));
            for (int c : children[v]) walk(c);
        };
        walk(s);
        return low;
    };
    const double root_height = joint_mean[root].dot(kUp);
    std::vector<int> legs, ups;
    for (int c : children[root]) (subtree_low(c) < root_height - 0.25 ? legs : ups).push_back(c);
    // Forward: the feet's direction from the ankle, else the take's travel, else +Z.
    Eigen::Vector3d forward = Eigen::Vector3d::Zero();
    for (int leg : legs) {
        int s = leg, depth = 1;
        while (children[s].size() == 1) s = children[s][0], ++depth;
        if (depth >= 3) forward += centre[s] - joint_mean[s];
    }
    if (forward.norm() < 1e-6) {
        const auto& r = joint_track[root];
        int first = -1, last = -1;
        for (int f = 0; f < static_cast<int>(r.size()); ++f)
            if (r[f].allFinite()) last = f, first = first < 0 ? f : first;
        if (first >= 0) forward = r[last] - r[first];
    }
    forward -= kUp * kUp.dot(forward);
    if (forward.norm() < 0.05) forward = Eigen::Vector3d::UnitZ();
    forward.normalize();
    const Eigen::Vector3d left = kUp.cross(forward);

    std::vector<std::string> name(S);
    int unnamed = 0;
    auto fallback = [&](int s) { return "joint_" + std::to_string(++unnamed) + "_" + std::to_string(s); };
    auto side_of = [&](int s, int base) { return (joint_mean[s] - joint_mean[base]).dot(left) >= 0 ? "l_" : "r_"; };
    // A chain of single children named in order; branching or longer chains keep fallbacks.
    std::vector<std::string> end_name(S);
    auto name_chain = [&](int s, const std::string& side, const std::vector<std::string>& names, const std::string& end) {
        for (std::size_t i = 0; i < names.size(); ++i) {
            name[s] = side + names[i];
            if (children[s].size() != 1) {
                if (children[s].empty()) end_name[s] = i + 1 < names.size() ? side + names[i + 1] : side + end;
                return;
            }
            s = children[s][0];
        }
    };
    name[root] = legs.empty() ? "root" : "pelvis";
    if (legs.size() <= 2)
        for (int leg : legs) {
            const std::string side = legs.size() == 2 ? side_of(leg, root) : side_of(leg, root);
            name_chain(leg, side, {"hip", "knee", "ankle"}, "toe");
        }
    auto name_upper = [&](int base) {
        // Arms: the chain farthest to the left and the one farthest to the right; the head: one
        // remaining chain going up.
        std::vector<int> rest;
        for (int c : children[base])
            if (name[c].empty()) rest.push_back(c);  // not a leg
        auto lateral = [&](int c) { return (joint_mean[c] - joint_mean[base]).dot(left); };
        std::sort(rest.begin(), rest.end(), [&](int x, int y) { return lateral(x) > lateral(y); });
        if (rest.size() >= 2 && lateral(rest.front()) > 0.05 && lateral(rest.back()) < -0.05) {
            name_chain(rest.front(), "l_", {"shoulder", "elbow", "wrist"}, "hand");
            name_chain(rest.back(), "r_", {"shoulder", "elbow", "wrist"}, "hand");
            rest = std::vector<int>(rest.begin() + 1, rest.end() - 1);
        }
        if (rest.size() == 1 && children[rest[0]].empty() && (joint_mean[rest[0]] - joint_mean[base]).dot(kUp) > 0) {
            name[rest[0]] = "neck";
            end_name[rest[0]] = "head";
        }
    };
    if (!legs.empty() && ups.size() == 1 && !children[ups[0]].empty()) {
        name[ups[0]] = "chest";
        name_upper(ups[0]);
    } else {
        name_upper(root);  // the trunk rigid with the pelvis: arms and head hang from the root
    }
    std::set<std::string> taken;
    for (int s : order) {
        if (name[s].empty() || taken.count(name[s])) name[s] = fallback(s);
        taken.insert(name[s]);
    }

    // The skeleton: segment joints parents first, a leaf's end joint after it. Rest pose: the
    // frame seeing the most segments, turned so the body faces +Z.
    std::vector<Node> nodes;
    std::vector<int> node_of(S, -1);
    for (int s : order) {
        Node n;
        n.name = name[s];
        n.segment = s;
        n.parent = out.segment_parent[s] >= 0 ? node_of[out.segment_parent[s]] : -1;
        n.track = joint_track[s];
        node_of[s] = static_cast<int>(nodes.size());
        nodes.push_back(n);
        if (children[s].empty()) {
            const auto end = track_point(poses[s], Eigen::Vector3d::Zero());  // the markers' centre
            if ((at_reference(end) - joint_mean[s]).norm() > 0.03) {
                std::string e = end_name[s].empty() ? name[s] + "_end" : end_name[s];
                if (taken.count(e)) e = name[s] + "_end";
                taken.insert(e);
                nodes.push_back({e, s, node_of[s], end});
            }
        }
    }
    const int F = markers.frame_count();
    int rest_frame = 0, rest_seen = -1;
    for (int f = 0; f < F; ++f) {
        int seen = 0;
        for (const auto& n : nodes) seen += n.track[f].allFinite();
        if (seen > rest_seen) rest_seen = seen, rest_frame = f;
    }
    Eigen::Matrix3d turn;  // world -> rest: forward to +Z, left to +X
    turn.row(0) = left.transpose(), turn.row(1) = kUp.transpose(), turn.row(2) = forward.transpose();
    std::vector<Eigen::Vector3d> rest(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Eigen::Vector3d p = nodes[i].track[rest_frame];
        if (p.allFinite()) {
            rest[i] = turn * p;
        } else {  // not seen there: the mean offset from its parent over the take
            const int parent = nodes[i].parent;
            rest[i] = parent >= 0 ? Eigen::Vector3d(rest[parent] + turn * (mean_of(nodes[i].track) - mean_of(nodes[parent].track)))
                                  : Eigen::Vector3d(turn * mean_of(nodes[i].track));
        }
    }
    Skeleton sk;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        Joint j;
        j.name = nodes[i].name;
        j.parent = nodes[i].parent;
        j.offset = j.parent >= 0 ? Eigen::Vector3d(rest[i] - rest[j.parent]) : Eigen::Vector3d(0, rest[i].y(), 0);
        j.channels = default_channels(j.parent < 0);
        sk.joints.push_back(j);
    }
    sk.validate();
    out.skeleton = template_from_skeleton(sk, "inferred");
    out.skeleton.description = "inferred from the markers' motion";
    out.segment_joint.assign(S, "");
    for (int s : order) out.segment_joint[s] = name[s];

    // The marker set: every joint a fixed point in its segment's three-marker frame.
    MarkerSet& set = out.set;
    set.name = "inferred";
    set.description = "inferred from the markers' motion: " + std::to_string(S) + " rigid segments";
    std::vector<std::vector<int>> frame_cols(S);
    for (int s = 0; s < S; ++s) frame_cols[s] = frame_markers(segs.members[s], segs.shape[s]);
    for (const auto& n : nodes) {
        JointFormula f;
        f.joint = n.name;
        for (int k : frame_cols[n.segment]) f.cluster.push_back(markers.names[k]);
        f.cluster_offset = place_in_cluster(markers, frame_cols[n.segment], [&](int fr) { return n.track[fr]; });
        if (!f.cluster_offset) continue;
        set.joints.push_back(f);
    }
    for (int s = 0; s < S; ++s)
        for (int k : segs.members[s]) set.markers.push_back({markers.names[k], "", name[s], false, {}});
    // Markers of a segment beyond its three frame markers are declared (they belong to it) but
    // not read; the report lists them as unused.
    std::set<std::string> read;
    for (const auto& f : set.joints) read.insert(f.cluster.begin(), f.cluster.end());
    set.markers.erase(std::remove_if(set.markers.begin(), set.markers.end(), [&](const MarkerDefinition& d) { return !read.count(d.name); }),
                      set.markers.end());

    double worst = 0, sum = 0;
    int fitted = 0;
    for (int s : order)
        if (out.segment_parent[s] >= 0) worst = std::max(worst, out.joint_fits[s].rms_m), sum += out.joint_fits[s].rms_m, ++fitted;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%d rigid segments (distance spread cut at %.1f mm), %d joints, joint fit rms mean %.1f mm, worst %.1f mm",
                  S, segs.cut_m * 1000, sk.joint_count(), fitted ? 1000 * sum / fitted : 0.0, 1000 * worst);
    out.summary = buf;
    return out;
}

}  // namespace huecap
