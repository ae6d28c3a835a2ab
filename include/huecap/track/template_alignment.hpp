#pragma once
// Labelling a point cloud with no history: the tracker model's rest pose is placed on the
// observed points (a rotation about the vertical, a scale and a translation) and each colour's
// points are assigned to that colour's markers by a minimum-cost assignment.
#include <Eigen/Geometry>
#include <vector>

#include "huecap/track/tracker_model.hpp"

namespace huecap {

struct TemplateFit {
    // world = scale * yaw_rotation * rest + translation
    double yaw_rad = 0.0;
    double scale = 1.0;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    std::vector<int> point_of_marker;  // per marker: index into the points, or -1
    int labelled = 0;                  // markers given a point
    double rms_m = 0.0;                // over labelled markers, after the fit

    Eigen::Vector3d place(const Eigen::Vector3d& rest) const;
};

struct AlignmentOptions {
    double max_distance_m = 0.5;   // a point further than this from its placed marker is not it
    double min_scale = 0.7, max_scale = 1.4;
    int yaw_steps = 24;       // starting yaws tried (the fit refines each)
    int iterations = 8;       // assign / fit rounds per starting yaw
};

// Best fit over all starting yaws: most markers labelled, then least squared distance. Points
// of classes no marker has are ignored. `points` with fewer than 3 of the model's classes give
// labelled == 0.
TemplateFit align_template(const TrackerModel& model, const std::vector<FramePoint>& points,
                           const AlignmentOptions& options = {});

// The fit alone, from markers already labelled (`labelled[m]` NaN when marker m is not): how a
// marker never seen yet is predicted. Needs 3 labelled markers for the yaw and scale; with
// fewer, only the translation is fitted (yaw 0, scale 1).
TemplateFit fit_template(const TrackerModel& model, const std::vector<Eigen::Vector3d>& labelled,
                         const AlignmentOptions& options = {});

// The same with the yaw and scale known (the body's facing and size from earlier frames): only
// the translation is fitted, so one labelled marker is enough.
TemplateFit fit_template_translation(const TrackerModel& model, const std::vector<Eigen::Vector3d>& labelled,
                                     double yaw_rad, double scale);

}  // namespace huecap
