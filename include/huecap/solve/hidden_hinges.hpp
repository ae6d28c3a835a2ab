#pragma once
// A limb whose knee or elbow, or the ankle or wrist below it, is hidden (a marker behind the
// other leg or the body): its bend taken from what is known instead of from targets
// interpolated across the gap, which keep neither the bone lengths nor a plausible bend.
//
// For every hinge joint (knee) with a targeted parent (hip) and child (ankle), in the frames
// where the knee or the ankle is missing or only bridged across a gap (the hip may be bridged:
// it rides on the pelvis), the bend is the fusion of:
//  - continuity: the solved bend of the frames either side of the run where knee and ankle are
//    seen, Hermite-interpolated (held at the take's ends), sure near those frames and less so
//    inside the run (sigma = bend_drift times the Brownian-bridge time to them);
//  - the triangle, where the ankle is measured and only the knee is hidden: the hip-ankle
//    distance against the thigh and shank lengths, its bias and noise learned over the frames
//    where the bend is seen; sure when the limb is well bent and hardly at all near straight
//    (a 3 mm error in that distance is 10 degrees at a 6 degree bend).
// The hidden targets are then placed where that bend puts them, in the plane normal to the
// hinge's axis (from the solved pose), at the learned bone lengths: the knee from the hip
// towards the ankle, the ankle from the knee. They are no longer bridged guesses (full weight),
// so the next solve bends the limb as fused.
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct HiddenHingeOptions {
    bool enabled = true;
    double bend_drift_deg = 300.0;       // deg per second of the Brownian-bridge time into a run (a walking knee turns at up to about 350 deg/s)
    double distance_noise_floor_m = 0.004;  // the least noise of the hip-ankle distance
};

// Replaces the hidden samples of every limb's hinge and child targets in `targets` (see above),
// from the solved `clip` (its bone lengths, hinge axes, and the bend where all three were seen).
// Returns the number of frames in which a limb's targets were placed.
int place_hidden_hinges(JointTargets& targets, const Clip& clip, const std::vector<std::optional<Hinge>>& hinges,
                        const HiddenHingeOptions& options = {});

}  // namespace huecap
