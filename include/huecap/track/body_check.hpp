#pragma once
// The per-frame check of a frame's labels against the body, as Vicon's labeller and Qualisys
// AIM re-identify markers: among the points of one colour, the assignment to that colour's
// markers that best fits the body replaces the tracker's when it fits clearly better. Fit is
// judged by
// - bone lengths: each marker's distance to its parent (TrackerMarker::parent), from the rest
//   pose times the body's scale until the take has taught the real length;
// - the order along a chain: the end of a chain (a wrist) is farther from the chain's start
//   (the shoulder) than the middle (the elbow);
// - left and right from the body's facing: a marker within two bones of the body's midline
//   (shoulder, elbow, hip, knee) sits on its side of the midline marker it hangs from (the
//   chest, the pelvis); the ends of the limbs may cross over.
// Because none of these depend on where the markers were a frame ago, a swap made by the
// frame-to-frame tracker (fast motion, a low frame rate, a take starting in any pose) is
// repaired as soon as the body shows it.
#include <cmath>
#include <vector>

#include "huecap/track/tracker_model.hpp"

namespace huecap {

struct BodyCheckOptions {
    bool enabled = true;
    // A bone's tolerance: before it is learnt, bone_tolerance_m plus depth_sigma_px eq. 11 steps
    // of each end plus prior_fraction of its length; once learnt (learn_min_frames samples),
    // the larger of bone_tolerance_m and 3 standard deviations of the learnt length.
    double bone_tolerance_m = 0.04;
    double depth_sigma_px = 0.25;
    double prior_fraction = 0.10;
    int learn_min_frames = 5;
    // Costs, in units of (bone error / tolerance)^2, capped at max_bone_cost per bone.
    double max_bone_cost = 9.0;
    // A chain's end nearer its start than its middle by d costs order_cost (d / t)^2 (capped at
    // max_bone_cost), t = order_tolerance_m plus order_fraction of the middle's distance from the
    // start: a swapped elbow and wrist put the end nearer by a bone's length, while a knee bent
    // past about 115 degrees (a crouch) brings the ankle nearer the hip than the knee by a few
    // centimetres, and a poor point of a partly hidden knee moves it by as much.
    double order_cost = 1.0;
    double order_tolerance_m = 0.05;
    double order_fraction = 0.2;
    double side_cost = 2.0;       // a sided marker on the wrong side of the midline
    // A marker given another point than the tracker's: how much better the body must fit for
    // the check to overrule the tracker (a swap of two markers costs twice this).
    double change_cost = 0.4;
    // No point for a marker the tracker labelled: one it tracked steadily (in the last frame
    // too), one it just found again or kept by prediction alone.
    double steady_gap_cost = 6.0;
    double gap_cost = 3.0;
    double lost_gap_cost = 1.0;   // no point for a marker the tracker could not find
    // Plus this per labelled child marker: a gap leaves its children's bones unchecked, so
    // without it dropping a pelvis would be a cheap way out of a swapped hip. Children that are
    // gaps themselves cost nothing: a pelvis hidden side-on with its far hip is no reason to
    // put it on the neck's point.
    double child_gap_cost = 2.0;
    // Where the rest pose placed on this frame's body puts the trunk's markers (the midline and
    // the markers hanging off it: shoulders, hips): a trunk marker further than this from its
    // placement pays for the excess as for a bone error (in bone_tolerance_m); a child of a gap
    // on the trunk (an elbow when its shoulder is hidden, side-on) is checked against that
    // parent's placement, its bone's tolerance widened by this much: the one thing that tells an
    // elbow from its wrist of one colour then.
    double placed_tolerance_m = 0.08;
    // A trunk label that spoils the placement is left out of it only when it is at least this
    // far from where the others put it (about a bone: a hidden shoulder on its elbow's point).
    double placed_outlier_m = 0.20;
    // Solves tried while settling markers of one colour that the tree alone put on one point.
    int max_conflict_solves = 64;
};

class BodyCheck {
public:
    // Throws Error when the model is invalid.
    BodyCheck(TrackerModel model, BodyCheckOptions options = {});

    // `point_of_marker`: the tracker's labels (per marker an index into `points`, or -1).
    // `scale`: the body's size over the rest pose's. Returns the labels of least cost (see
    // BodyCheckOptions): the tracker's unless the body fits another assignment clearly better.
    // A marker the tracker left a gap (lost, or a point two markers could claim) may take a
    // point that fits its bones.
    // `steady` (per marker, may be empty): the tracker followed the marker from the last frame,
    // so taking its label away costs more. `placed` (per marker, may be empty, NaN for none):
    // where the rest pose fitted to this frame's labels puts each marker; a trunk marker's
    // placement stands in for it when it is a gap (see placed_tolerance_m).
    std::vector<int> check(const std::vector<FramePoint>& points, const std::vector<int>& point_of_marker,
                           double scale, const std::vector<char>& steady = {},
                           const std::vector<Eigen::Vector3d>& placed = {}) const;

    // Learns bone lengths from a frame's final labels (bones within twice their tolerance) and
    // the body's facing from its trunk (the markers hanging off the midline: shoulders, hips).
    void learn(const std::vector<FramePoint>& points, const std::vector<int>& point_of_marker, double scale);
    // The facing when there is no history yet: the rest pose turned by yaw_rad about +Y (as the
    // start alignment found it).
    void set_facing(double yaw_rad);
    // The body's facing as a yaw about +Y (set_facing's convention), from the last learn().
    double facing_yaw() const { return std::atan2(-lateral_.z(), lateral_.x()); }

    // The cost of labels under the body model (what check minimises; for tests and reports).
    double cost(const std::vector<FramePoint>& points, const std::vector<int>& point_of_marker,
                const std::vector<int>& tracker_labels, double scale,
                const std::vector<Eigen::Vector3d>& placed = {}) const;

    const BodyCheckOptions& options() const { return options_; }
    // Marker m is on the trunk: on the midline or hanging off a midline marker.
    bool on_trunk(std::size_t m) const { return on_trunk_.at(m) != 0; }

private:
    struct BoneLength {
        int frames = 0;
        double mean = 0.0, m2 = 0.0;
        double std_dev() const { return frames > 1 ? std::sqrt(m2 / (frames - 1)) : 0.0; }
    };
    // Length and tolerance of marker m's bone to its parent for points a and b.
    void bone(std::size_t m, const FramePoint& a, const FramePoint& b, double scale, double& length,
              double& tolerance) const;
    // (bone error / (tolerance + extra_tolerance))^2, capped at max_bone_cost.
    double bone_cost(std::size_t m, const FramePoint& a, const FramePoint& b, double scale,
                     double extra_tolerance = 0.0) const;
    // Marker m on point a while its parent is a gap: child_gap_cost, plus its bone to the
    // parent's placement when the parent is on the trunk and placed.
    double gap_parent_cost(std::size_t m, const FramePoint& a, const std::vector<Eigen::Vector3d>& placed,
                           double scale) const;
    // Marker m on `point` (-1: none): agreement with the tracker and a trunk marker's distance
    // to its placement.
    double unary_cost(std::size_t m, int point, const std::vector<FramePoint>& points, const std::vector<int>& tracker,
                      const std::vector<char>& steady, const std::vector<Eigen::Vector3d>& placed) const;
    // Where marker k is for the side and order terms: its point, else a trunk marker's placement.
    bool stand_in(std::size_t k, int point, const std::vector<FramePoint>& points,
                  const std::vector<Eigen::Vector3d>& placed, Eigen::Vector3d& x) const;
    double side_cost(std::size_t m, const Eigen::Vector3d& x, const Eigen::Vector3d& anchor) const;
    // Marker m on `point` with its parent on `parent_point` (-1: gaps): its bone, and its side
    // when its midline marker is its parent.
    double edge_cost(std::size_t m, int point, int parent_point, const std::vector<FramePoint>& points,
                     const std::vector<Eigen::Vector3d>& placed, double scale) const;
    // With its grandparent too: the order along the chain, and its side when its midline marker
    // is its grandparent.
    double chain_cost(std::size_t m, int point, int parent_point, int grandparent_point,
                      const std::vector<FramePoint>& points, const std::vector<Eigen::Vector3d>& placed) const;

    TrackerModel model_;
    BodyCheckOptions options_;
    std::vector<int> grandparent_;     // per marker, or -1
    std::vector<std::vector<int>> children_;  // per marker
    std::vector<int> order_;           // markers, leaves first
    std::vector<char> on_trunk_;       // per marker: on the midline or hanging off it
    std::vector<int> side_;            // per marker: +1 left, -1 right, 0 not sided
    std::vector<int> midline_anchor_;  // per sided marker: the midline marker it hangs from
    std::vector<double> rest_length_;  // per marker: rest distance to its parent (NaN without one)
    std::vector<BoneLength> learnt_;   // per marker: its bone to its parent
    Eigen::Vector3d lateral_ = Eigen::Vector3d::UnitX();  // the body's left, horizontal, unit
};

}  // namespace huecap
