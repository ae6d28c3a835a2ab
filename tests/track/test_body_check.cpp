// The per-frame body check: labels hold on a limb-colour suit (three markers of one colour
// along each arm and leg) and on paper15, at 30, 10 and 3 frames per second, walking and
// swinging the arms fast, facing any way and starting mid-motion; switched off, swaps stay.
#include <gtest/gtest.h>

#include "huecap/error.hpp"
#include "huecap/track/marker_tracker.hpp"
#include "labelled_scenario.hpp"

using namespace huecap;
using namespace huecap::test;

namespace {

struct Motion {
    const char* name;
    WalkSettings settings;
};

std::vector<Motion> motions(double rate) {
    WalkSettings walk;
    walk.rate = rate;
    walk.heading_rad = 2.1;
    walk.start_s = 0.37;  // mid-step, arms out of the rest pose
    WalkSettings swing = walk;
    swing.heading_rad = -0.6;
    swing.speed_m_s = 0.3;
    swing.arms.swing_deg = 75;   // arms swung up to near horizontal and back
    swing.arms.bend_deg = 35;
    swing.arms.bend_wave_deg = 30;
    swing.arm_hz = 1.4;          // wrists at up to about 5 m/s
    swing.start_s = 1.13;
    WalkSettings away = walk;
    away.heading_rad = M_PI;     // walking away from the cameras
    return {{"walk", walk}, {"fast arms", swing}, {"walk away", away}};
}

struct Cell {
    Score score;
    double mislabelled_fraction() const { return score.labelled > 0 ? double(score.wrong) / score.labelled : 0.0; }
    double found_fraction() const { return score.visible > 0 ? double(score.labelled) / score.visible : 0.0; }
};

Cell run(const WalkSettings& s, const std::vector<int>& colours, bool body_check, unsigned seed) {
    const int frames = static_cast<int>(std::lround(20 * s.rate));  // 20 seconds
    const Scenario sc = make_scenario(s, frames, {{"r_knee", frames / 3, frames / 3 + frames / 40}}, seed, colours);
    TrackerOptions options;
    options.rate = s.rate;
    options.body_check.enabled = body_check;
    const MarkerSequence seq = track_take(walk_tracker_model(colours), sc.points, options);
    return {score(sc, seq, false)};
}

// Each truth marker but those `hidden` as a point of its colour with 1 cm of noise, in marker
// order; `index` gets each marker's point (-1 for a hidden one).
std::vector<FramePoint> noisy_points(const std::vector<Eigen::Vector3d>& truth, const std::vector<int>& colours,
                                     std::mt19937& rng, std::vector<int>& index, const std::vector<int>& hidden = {},
                                     double depth_resolution_m = 0.05) {
    std::normal_distribution<double> noise(0, 0.01);
    std::vector<FramePoint> points;
    index.assign(truth.size(), -1);
    for (std::size_t m = 0; m < truth.size(); ++m) {
        if (std::find(hidden.begin(), hidden.end(), static_cast<int>(m)) != hidden.end()) continue;
        index[m] = static_cast<int>(points.size());
        points.push_back({truth[m] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), colours[m], depth_resolution_m, 0.9});
    }
    return points;
}

}  // namespace

// Three colours (left side, right side, midline: skeletons/README.md's minimum) hold at every
// rate too: the order along each chain, judged in the check's own solve, tells an arm's three
// markers from the same side's leg where the bones alone did not at 3 frames per second.
TEST(BodyCheck, LabelsHoldOnEverySchemeRateAndMotion) {
    struct Scheme {
        const char* name;
        std::vector<int> colours;
        double slowest_rate;  // judged down to this rate
    };
    const std::vector<int> sides3 = {yellow, yellow, yellow, yellow, red,   red,   red,   green,
                                     green,  green,  red,    red,    red,   green, green, green};
    const std::vector<Scheme> schemes = {
        {"paper15", paper15_colours(), 3.0}, {"limbs16", limb_colours(), 3.0}, {"sides3", sides3, 3.0}};
    std::printf("%-8s %5s %-10s %8s %8s %10s\n", "scheme", "fps", "motion", "wrong%", "found%", "swap>=fr");
    unsigned seed = 1;
    for (const Scheme& scheme : schemes)
        for (double rate : {30.0, 10.0, 3.0})
            for (const Motion& motion : motions(rate)) {
                const Cell c = run(motion.settings, scheme.colours, true, ++seed);
                std::printf("%-8s %5.0f %-10s %8.2f %8.2f %10d\n", scheme.name, rate, motion.name,
                            100 * c.mislabelled_fraction(), 100 * c.found_fraction(), c.score.longest_wrong_run);
                if (rate < scheme.slowest_rate) continue;
                const std::string cell = std::string(scheme.name) + " " + std::to_string(int(rate)) + " fps " + motion.name;
                EXPECT_LE(c.mislabelled_fraction(), 0.005) << cell;
                EXPECT_LE(c.score.longest_wrong_run, 3) << cell;
                EXPECT_GE(c.found_fraction(), 0.98) << cell;
            }
}

// The case: a limb-colour suit and large, fast arm movements at 10 frames per second.
// Frame to frame, the elbow and wrist of one arm (one colour) are easily swapped; without the
// body check the swap stays, with it the bones put it right.
TEST(BodyCheck, SwitchedOffTheSwapStays) {
    WalkSettings s = motions(10.0)[1].settings;
    const int frames = 200;  // 20 seconds
    const Scenario sc = make_scenario(s, frames, {}, 5, limb_colours());
    TrackerOptions on, off;
    on.rate = off.rate = s.rate;
    off.body_check.enabled = false;
    const Score with = score(sc, track_take(walk_tracker_model(limb_colours()), sc.points, on), false);
    const Score without = score(sc, track_take(walk_tracker_model(limb_colours()), sc.points, off), false);
    std::printf("limbs16, 10 fps, fast arms: %d of %d labelled wrong with the body check (longest %d frames), "
                "%d of %d without (longest %d frames)\n",
                with.wrong, with.labelled, with.longest_wrong_run, without.wrong, without.labelled, without.longest_wrong_run);
    EXPECT_LE(with.longest_wrong_run, 3);
    EXPECT_LE(with.wrong, 0.005 * with.labelled);
    EXPECT_GT(without.longest_wrong_run, 3);
    EXPECT_GT(without.wrong, 10 * std::max(1, with.wrong));
}

// Side-on, the far shoulder is hidden: an elbow and its wrist of one colour then fit their one
// bone either way round. Where the body puts the hidden shoulder (the rest pose placed on this
// frame's trunk) tells them apart; without that placement a swap made by the tracker stays.
TEST(BodyCheck, AHiddenShoulderPlacedByTheBodyTellsElbowFromWrist) {
    WalkSettings s = motions(10.0)[1].settings;  // fast arms
    const std::vector<int> colours = limb_colours();
    const std::vector<std::vector<Eigen::Vector3d>> truth = synthetic_walk(40, s);
    const TrackerModel model = walk_tracker_model(colours);
    const int shoulder = index_of("l_shoulder"), elbow = index_of("l_elbow"), wrist = index_of("l_wrist");
    std::mt19937 rng(3);  // 1 cm noise on the points; the placement 4.7 cm off
    int repaired = 0, repaired_without = 0, frames = 0;
    for (std::size_t f = 0; f < truth.size(); ++f) {
        // Frames where the wrist is clearly (20 cm) further from the shoulder than the elbow.
        const double to_elbow = (truth[f][elbow] - truth[f][shoulder]).norm();
        const double to_wrist = (truth[f][wrist] - truth[f][shoulder]).norm();
        if (to_wrist - to_elbow < 0.2) continue;
        ++frames;
        std::vector<int> swapped;
        const std::vector<FramePoint> points = noisy_points(truth[f], colours, rng, swapped, {shoulder});
        std::vector<int> correct = swapped;
        std::swap(swapped[static_cast<std::size_t>(elbow)], swapped[static_cast<std::size_t>(wrist)]);
        std::vector<Eigen::Vector3d> placed(16, Eigen::Vector3d::Constant(std::nan("")));
        placed[static_cast<std::size_t>(shoulder)] = truth[f][static_cast<std::size_t>(shoulder)] + Eigen::Vector3d(0.03, -0.03, 0.02);
        const BodyCheck check(model);
        repaired += check.check(points, swapped, 1.0, {}, placed) == correct;
        repaired_without += check.check(points, swapped, 1.0) == correct;
    }
    std::printf("%d frames: the swap repaired in %d with the shoulder placed, in %d without\n", frames, repaired,
                repaired_without);
    ASSERT_GE(frames, 10);
    // (26 frames: 26 with, 12 without.)
    EXPECT_GE(repaired, 0.85 * frames);
    EXPECT_LE(repaired_without, 0.5 * frames);
}

// An actor whose neck and head markers sit unlike the rest pose's (chest to neck 12 cm and neck
// to head 13 cm, where the rest pose has 21 and 17): on the limb-colour suit both are yellow, and
// the rest pose's bones fit the swapped pair about as well (chest to head 25 cm is as near 21 as
// 12 is). The head is the end of the chain from the chest, farther from it than the neck: judged
// in the body check's own solve (not against the tracker's labels, which hold the swap), the
// order puts a swap the tracker made right.
TEST(BodyCheck, ANeckAsFarFromTheChestAsTheHeadFromTheNeckIsToldByTheChainOrder) {
    WalkSettings s = motions(10.0)[1].settings;  // fast arms
    s.neck_shift_m = -0.09;                      // chest 1.22 m, neck 1.34, head 1.46 (+5 cm forward)
    s.head_shift_m = -0.14;
    const std::vector<int> colours = limb_colours();
    const std::vector<std::vector<Eigen::Vector3d>> truth = synthetic_walk(60, s);
    const BodyCheck check(walk_tracker_model(colours));
    const int neck = index_of("neck"), head = index_of("head");
    std::mt19937 rng(11);
    int repaired = 0;
    for (const std::vector<Eigen::Vector3d>& frame : truth) {
        std::vector<int> correct;
        const std::vector<FramePoint> points = noisy_points(frame, colours, rng, correct);
        std::vector<int> swapped = correct;
        std::swap(swapped[static_cast<std::size_t>(neck)], swapped[static_cast<std::size_t>(head)]);
        repaired += check.check(points, swapped, 1.0) == correct;
    }
    std::printf("neck and head swapped by the tracker: repaired in %d of %zu frames\n", repaired, truth.size());
    // (58 of 60 frames; with the order judged against the tracker's labels, 0.)
    EXPECT_GE(repaired, 0.8 * static_cast<double>(truth.size()));
}

