#pragma once
// How close a capture and a solve came to the ground truth of a synthetic take: the figures of
// `huecap demo`'s accuracy table and of the end-to-end tests.
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/synth/synth.hpp"
#include "huecap/synth/visibility.hpp"

namespace huecap::synth {

struct MarkerAccuracy {
    long samples = 0;          // captured samples compared (both present)
    long truth_samples = 0;    // truth samples in the compared frames
    double rms_mm = 0.0, max_mm = 0.0;
    long mislabelled = 0;      // samples nearer another truth marker than their own
    std::vector<double> rms_mm_per_marker;  // in truth order, NaN when never captured
};

// Frames are matched by index, markers by name. Throws Error when no name matches.
MarkerAccuracy compare_markers(const MarkerSequence& captured, const MarkerSequence& truth);

struct MotionAccuracy {
    double joint_rms_mm = 0.0;  // over the joints both clips name (and `joints`, when given)
    double knee_rms_deg = 0.0;  // flexion, both knees
    double elbow_rms_deg = 0.0;
    int frames = 0;
    // compare_joint_tracks only: the joints compared and the RMS error of each (mm).
    std::vector<std::string> joint_names;
    std::vector<double> rms_mm_per_joint;
};

// Frames matched by index. `joints`: names to compare, empty for all shared names.
MotionAccuracy compare_motions(const Clip& solved, const Clip& truth, const std::vector<std::string>& joints = {});

// World positions of named joints, frame by frame: what a solved skeleton and the truth of a
// synthetic take both reduce to, so that skeletons named and built differently (paper15, CMU,
// Mixamo) are judged the same way.
struct JointTracks {
    std::vector<std::string> names;
    int frames = 0;
    std::vector<Eigen::Vector3d> positions;  // frame-major: frame * names.size() + joint; metres

    const Eigen::Vector3d& at(int frame, int joint) const {
        return positions[static_cast<std::size_t>(frame) * names.size() + static_cast<std::size_t>(joint)];
    }
    int find(const std::string& name) const;  // -1 when absent
};

// The joints of `clip` for `names`, each a body role (role_name: "l_knee", ...) played by one of
// the clip's joints, else a joint name, as plan_synth places markers. Names that find no joint
// are left out.
JointTracks joint_tracks(const Clip& clip, const std::vector<std::string>& names);

// The ground truth of a synthetic take for the joints its markers mark: under each truth
// marker's name (a paper15 joint), the source motion's joint that marker sits on, per output frame.
JointTracks truth_joint_tracks(const SynthPlan& plan);

// Frames matched by index, joints by name (those of `truth` that `solved` has; throws Error when
// none). Knee and elbow flexion: the angle between the upper and the lower segment at the joint
// (hip-knee-ankle, shoulder-elbow-wrist; 0 = straight), from each side's joint positions alike,
// so it does not depend on how either rig splits rotations between joints. Non-finite positions
// are left out; a figure with nothing to compare is NaN.
MotionAccuracy compare_joint_tracks(const JointTracks& solved, const JointTracks& truth);

// A solve of a synthetic take against its truth: the solved joints playing the roles the truth
// markers are named after, against the source motion's joints under those markers, whatever
// skeleton the source motion has.
MotionAccuracy compare_with_synth_truth(const Clip& solved, const SynthPlan& plan);

// Feet against the truth: the frames where the true ankle stands (horizontal speed under
// stance_speed, 0.1 m/s), and how fast the solved ankle and toe move horizontally in those
// frames beside the truth's own (the toe's NaN when either skeleton has none).
struct FootAccuracy {
    std::string foot;             // "left", "right"
    int stance_frames = 0;
    double true_ankle_speed = 0.0, solved_ankle_speed = 0.0;  // mean over the stance frames, m/s
    double true_toe_speed = 0.0, solved_toe_speed = 0.0;
};

// How far the solved joints go below the floor (the truth's, world Y = 0, where the actor
// walks): the lowest solved joint over the take, height in metres (negative: below the floor).
struct FloorAccuracy {
    std::string joint;
    int frame = 0;
    double lowest_m = 0.0;
};

std::vector<FootAccuracy> compare_feet(const Clip& solved, const Clip& truth, double stance_speed = 0.1);
FloorAccuracy lowest_joint(const Clip& solved);

// A synthetic take through capture and solve, judged against its truth: what `huecap demo`
// prints and the end-to-end tests assert on.
struct ChainAccuracy {
    MarkerAccuracy markers;       // captured markers against the truth markers
    MotionAccuracy motion;        // compare_with_synth_truth of the solved clip
    VisibleCount visible;         // truth samples both cameras saw (at the asked fraction), and those found
    double depth_m = 0.0;         // mean actor depth along the rig's axis
    double depth_resolution_m = 0.0;  // eq. 11 at that depth
    std::vector<FootAccuracy> feet;   // compare_feet of the solved clip against truth_clip(plan)
    FloorAccuracy floor;              // lowest_joint of the solved clip
};

ChainAccuracy judge_synth_take(const SynthPlan& plan, const TakeVisibility& seen, const MarkerSequence& captured,
                               const Clip& solved, double visible_fraction);

}  // namespace huecap::synth
