#pragma once
// Joint targets: the marker set applied to a take, giving per frame the position each joint
// of the skeleton should reach (NaN where the markers are missing or the joint has no formula).
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "huecap/marker_sequence.hpp"
#include "huecap/skeleton.hpp"
#include "huecap/solve/marker_set.hpp"

namespace huecap {

// A marker set tied to the columns of one file and the joints of one skeleton.
struct MarkerBinding {
    struct Term {
        int joint = -1;                  // skeleton joint index
        const JointFormula* formula = nullptr;
        std::vector<int> mean_columns;   // file columns of formula->markers
        std::vector<double> mean_weights;
        std::vector<int> x_from, x_to, y_from, y_to, width_from, width_to;
        std::vector<int> cluster_columns;  // set when the joint follows its cluster
        Eigen::Vector3d cluster_local = Eigen::Vector3d::Zero();  // joint in the cluster frame
    };
    std::vector<Term> terms;
    std::vector<std::string> unused_markers;     // labelled file markers the set does not read
    std::vector<std::string> skipped_joints;     // optional joints whose markers are absent
    // Required joints the file cannot define (joint, what it lacks): the solve leaves them to
    // their neighbours and the template.
    std::vector<std::pair<std::string, std::string>> undefined_joints;
    std::vector<std::pair<std::string, std::string>> name_mapping;  // set marker -> file label
};

// Matches file labels to the set's marker names and aliases by key (marker_names.hpp: case,
// separators, subject prefixes and side spellings do not matter; unlabelled "*12" points are
// ignored). A joint whose markers the file lacks is listed in undefined_joints. Throws Error
// when a formula names a joint the skeleton lacks, or when the set defines no joint at all.
// `set` must outlive the binding.
// `cluster_offsets` (joint name -> place in its cluster's frame, from a static trial) lets joints
// whose own markers are absent follow their cluster instead.
MarkerBinding bind_marker_set(const MarkerSet& set, const Skeleton& skeleton,
                              const std::vector<std::string>& file_labels,
                              const std::map<std::string, Eigen::Vector3d>& cluster_offsets = {});

// For every formula with a cluster whose markers and own markers the static trial carries: the
// joint's place in the cluster frame (origin the cluster mean, x to the second marker, y towards
// the third), median over the trial's frames. Keyed by joint name.
std::map<std::string, Eigen::Vector3d> learn_cluster_offsets(const MarkerSet& set, const Skeleton& skeleton,
                                                             const MarkerSequence& static_trial);

// A marker set for a skeleton whose joints the file's markers are named after (case-insensitive,
// prefixes removed): one marker per joint. Throws Error when no label matches any joint.
MarkerSet marker_set_from_joint_names(const Skeleton& skeleton, const std::vector<std::string>& file_labels);

struct JointTargets {
    int frames = 0;
    int joints = 0;
    double rate = 0.0;
    int first_frame = 1;
    std::vector<Eigen::Vector3d> positions;  // frame-major; NaN when missing
    std::vector<double> weights;             // per joint: cost weight, 0 for joints without a formula
    std::vector<std::string> sources;        // per joint: the markers it is made of, "" for none
    std::vector<std::uint8_t> bridged;       // frame-major, empty or 1 where a gap was bridged

    Eigen::Vector3d& at(int frame, int joint) { return positions[static_cast<std::size_t>(frame) * joints + joint]; }
    const Eigen::Vector3d& at(int frame, int joint) const {
        return positions[static_cast<std::size_t>(frame) * joints + joint];
    }
    bool has(int frame, int joint) const { return at(frame, joint).allFinite(); }
    bool targeted(int joint) const { return weights[joint] > 0; }
};

JointTargets compute_joint_targets(const MarkerBinding& binding, const MarkerSequence& markers,
                                   int joint_count);

}  // namespace huecap
