#pragma once
// Feet on the floor: which frames each foot stands (a contact track), and planting it there.
//
// Stance: the solved ankle moves horizontally slower than max_speed and stands within
// max_height of its lowest level in the take (its 5th percentile height, the take's floor for
// that foot); runs shorter than min_frames are dropped, and each run kept grows over the
// neighbouring frames where the ankle is low and within plant_radius of the run's place. Planting then changes the joint targets
// for a second solve: during each stance run the ankle's target is held at the run's mean
// horizontal place and never below its floor level, as sure as all the run's samples together
// (their shapes summed); a foot whose toe has no marker gets a toe target from the foot's
// plane: flat and still in stance (turned to the run's mean heading of the pelvis), square to
// the shin and facing the pelvis's way in swing (the shin's own twist is hardly fixed when the
// knee is nearly straight), never below toe_clearance over the floor, so the foot neither
// flaps nor sinks.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "huecap/clip.hpp"
#include "huecap/solve/joint_targets.hpp"
#include "huecap/solve/skeleton_template.hpp"

namespace huecap {

struct ContactOptions {
    enum class Mode { automatic, on, off };
    Mode mode = Mode::automatic;  // automatic: on for huecap's own captures (source_format "capture")
    double max_speed = 0.25;      // m/s, horizontal, of the solved ankle
    double max_height = 0.04;     // m above the foot's floor level
    int min_frames = 3;
    double plant_radius = 0.04;   // m: a run also takes the frames next to it whose low ankle is this near its place
    double toe_weight = 0.5;      // weight of a toe target made from the foot's plane
    // The floor (world Y; a huecap capture's rig pose stands on Y = 0) and how far a toe joint
    // without a marker stays above it (the toe's centre is about that far above the sole).
    double floor_y = 0.0;
    double toe_clearance = 0.02;
};

struct FootContacts {
    std::vector<std::string> feet;   // "left", "right": the feet the template has ankles for
    std::vector<int> ankle, toe;     // joint per foot; toe -1 when the template has none
    std::vector<double> floor_m;     // per foot: the ankle's floor level (world Y)
    int frames = 0;
    std::vector<std::uint8_t> stance;  // frame-major: frame * feet.size() + foot

    bool in_stance(int frame, int foot) const { return stance[static_cast<std::size_t>(frame) * feet.size() + foot] != 0; }
    int stance_frames(int foot) const;
};

// Stance per foot of a solved clip (the template names the ankles and toes by role).
FootContacts detect_foot_contacts(const Clip& clip, const SkeletonTemplate& skeleton, const ContactOptions& options);

// The targets of a second solve that keeps stance feet planted (see above).
void plant_feet(JointTargets& targets, const FootContacts& contacts, const Clip& solved,
                const SkeletonTemplate& skeleton, const ContactOptions& options);

// The contact track as CSV: frame, time, then one 0/1 column per foot ("left_contact", ...).
void write_contacts_csv(const FootContacts& contacts, double rate, int first_frame, const std::filesystem::path& path);

}  // namespace huecap
