#pragma once
// What the tracker knows about the markers: names, the colour class of each and a rough rest
// pose. Deliberately small, so tracking does not depend on how marker sets or skeletons are
// stored; the capture command fills it from a marker set and its skeleton template.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace huecap {

struct TrackerMarker {
    std::string name;
    int colour_class = -1;  // the detector's class index
    // Where the marker sits on the actor standing upright (metres, Y up, any origin and any
    // facing). Used to tell same-colour markers apart when tracking starts or a marker is
    // found again; a rough pose (arms down, legs straight) is enough.
    Eigen::Vector3d rest_position = Eigen::Vector3d::Zero();
    // The next marker towards the body's root along the skeleton (the shoulder for an elbow,
    // the elbow for a wrist, the pelvis for a hip), or -1: the bones whose lengths the
    // per-frame body check holds labels to. The order along a chain follows from it.
    int parent = -1;
    // On the body's midline in the rest pose (|x| under 5 cm, x the actor's left): the chest,
    // the pelvis, the head. The markers off it (shoulders, hips, limbs) say which way the body faces.
    bool on_midline() const;
};

struct TrackerModel {
    std::vector<TrackerMarker> markers;
    // Throws Error when empty, names repeat, a colour class is negative or the parents do not
    // form a forest (a parent out of range or a marker its own ancestor).
    void validate() const;
};

// A triangulated point of one frame: what the link table hands to the tracker.
struct FramePoint {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, metres, Y up
    int colour_class = -1;
    double depth_resolution_m = 0.0;  // eq. 11 at this point (widens the gates far away)
    double confidence = 1.0;          // 0..1, from the detector
    // The larger of its two blobs over a typical marker's blob at that depth (sqrt(area) x
    // depth, the frame's median; 1 when unknown): well above 1, two markers merged into one blob.
    double size_ratio = 1.0;
};

}  // namespace huecap
