// The tracker on a synthetic walk: labels from the rest pose at the first frame, no swaps
// while same-colour markers cross, gaps (not other markers) while a marker is hidden, and
// re-acquisition afterwards.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "huecap/error.hpp"
#include "huecap/track/marker_tracker.hpp"
#include "labelled_scenario.hpp"

using namespace huecap;
using namespace huecap::test;

namespace {

}  // namespace

TEST(MarkerTracker, WalkWithCrossingAndOcclusions) {
    WalkSettings s;
    s.heading_rad = 2.1;  // an arbitrary direction, not the rest pose's facing
    s.scale = 1.08;
    s.cross_from = 40;
    s.cross_to = 80;
    // A wrist hidden for 10 frames just after the crossing; a knee hidden for 10 frames while
    // the other knee passes it; the head hidden while the wrists (same colour) are near.
    const Scenario sc = make_scenario(s, 240, {{"l_wrist", 84, 93}, {"r_knee", 120, 129}, {"head", 58, 67}}, 11);
    TrackerOptions options;
    const MarkerSequence seq = track_take(walk_tracker_model(), sc.points, options);
    ASSERT_EQ(seq.frame_count(), 240);
    ASSERT_EQ(seq.marker_count(), 16);
    ASSERT_EQ(seq.residuals.size(), seq.positions.size());
    const Score r = score(sc, seq);
    std::printf("walk: %d of %d visible samples labelled, %d wrong, %d of %d hidden samples labelled\n", r.labelled,
                r.visible, r.wrong, r.hidden_labelled, r.hidden);
    EXPECT_EQ(r.wrong, 0);
    EXPECT_EQ(r.hidden_labelled, 0);
    EXPECT_GE(r.labelled, 0.99 * r.visible);
    // Gaps exactly where hidden, found again right after.
    const int lw = index_of("l_wrist"), rk = index_of("r_knee");
    for (int f = 84; f <= 93; ++f) EXPECT_TRUE(seq.is_missing(f, lw));
    EXPECT_FALSE(seq.is_missing(94, lw) && !sc.hidden[94][static_cast<std::size_t>(lw)]);
    EXPECT_FALSE(seq.is_missing(130, rk) && !sc.hidden[130][static_cast<std::size_t>(rk)]);
    // Confidence: present where labelled, NaN in gaps, lower right after a gap.
    for (int f = 0; f < seq.frame_count(); ++f)
        for (int m = 0; m < 16; ++m) {
            const float c = seq.residuals[static_cast<std::size_t>(f * 16 + m)];
            if (seq.is_missing(f, m)) EXPECT_TRUE(std::isnan(c));
            else EXPECT_TRUE(c > 0 && c <= 1) << c;
        }
    EXPECT_LT(seq.residuals[static_cast<std::size_t>(94 * 16 + lw)], seq.residuals[static_cast<std::size_t>(100 * 16 + lw)]);
}

TEST(MarkerTracker, FirstFrameLabelsAnyFacing) {
    // One frame at several headings: the rest-pose alignment alone must label all 16.
    for (double heading : {0.0, 0.8, 1.6, 3.1, -2.3}) {
        WalkSettings s;
        s.heading_rad = heading;
        s.scale = 0.93;
        const auto truth = synthetic_walk(7, s);
        std::vector<FramePoint> pts;
        for (std::size_t m = 0; m < 16; ++m) pts.push_back({truth[6][m], walk_markers()[m].colour, 0.05, 1.0});
        std::reverse(pts.begin(), pts.end());
        MarkerTracker tracker(walk_tracker_model());
        const TrackedFrame f = tracker.track(pts);
        for (std::size_t m = 0; m < 16; ++m) {
            ASSERT_EQ(f.point_of_marker[m], static_cast<int>(15 - m)) << "heading " << heading << " marker " << walk_markers()[m].name;
            EXPECT_LE(f.confidence[m], 0.5f);
        }
    }
}

TEST(MarkerTracker, WaitsForEnoughMarkersToStartAndRecoversAfterLosingAll) {
    WalkSettings s;
    const auto truth = synthetic_walk(60, s);
    MarkerTracker tracker(walk_tracker_model());
    auto all_points = [&](int f) {
        std::vector<FramePoint> pts;
        for (std::size_t m = 0; m < 16; ++m)
            pts.push_back({truth[static_cast<std::size_t>(f)][m], walk_markers()[m].colour, 0.05, 1.0});
        return pts;
    };
    // Two points only: no start, all gaps.
    std::vector<FramePoint> few = {all_points(0)[0], all_points(0)[1]};
    TrackedFrame f = tracker.track(few);
    for (int p : f.point_of_marker) EXPECT_EQ(p, -1);
    for (int k = 1; k < 20; ++k) tracker.track(all_points(k));
    for (int k = 20; k < 40; ++k) tracker.track({});  // everything hidden for 20 frames
    f = tracker.track(all_points(40));
    for (std::size_t m = 0; m < 16; ++m) EXPECT_EQ(f.point_of_marker[m], static_cast<int>(m));
}

TEST(MarkerTracker, RejectsBadModels) {
    EXPECT_THROW(MarkerTracker(TrackerModel{}), Error);
    TrackerModel twice = walk_tracker_model();
    twice.markers[1].name = twice.markers[0].name;
    EXPECT_THROW(MarkerTracker{twice}, Error);
    TrackerModel uncoloured = walk_tracker_model();
    uncoloured.markers[3].colour_class = -1;
    EXPECT_THROW(MarkerTracker{uncoloured}, Error);
}

TEST(MarkerTracker, FindsAnAnkleAgainAfterTwelveHiddenFramesWhileTheBodyWalksOn) {
    // An ankle hidden for 12 frames (the other leg in front) at five phases of the step: its
    // last position carried by the body's mean motion drifts off while the foot swings, so it
    // must be found again from where the rest pose placed on its neighbours puts it, and
    // never on another marker's point (or a stray point) while hidden.
    const int la = index_of("l_ankle");
    int on_time = 0;
    for (int from : {20, 33, 47, 61, 75}) {
        WalkSettings s;
        s.heading_rad = 0.7;
        const int to = from + 11;
        const Scenario sc = make_scenario(s, to + 20, {{"l_ankle", from, to}}, 100u + static_cast<unsigned>(from));
        const MarkerSequence seq = track_take(walk_tracker_model(), sc.points, TrackerOptions{});
        const Score r = score(sc, seq);  // fails the test on any wrong label
        EXPECT_EQ(r.wrong, 0) << "hidden from " << from;
        EXPECT_EQ(r.hidden_labelled, 0) << "hidden from " << from;
        int found = -1;
        for (int f = to + 1; f < seq.frame_count() && found < 0; ++f)
            if (!seq.is_missing(f, la)) found = f;
        std::printf("ankle hidden in frames %d-%d: found again at frame %d\n", from, to, found);
        ASSERT_GE(found, 0) << "hidden from " << from << ": never found again";
        // Within 1-2 frames where the rest-pose guess is good enough; within 10 frames (a third
        // of a second) at the worst phase of the swing.
        EXPECT_LE(found, to + 10) << "hidden from " << from;
        if (found <= to + 2) ++on_time;
        // Kept once found.
        for (int f = found; f < seq.frame_count(); ++f) {
            if (sc.hidden[static_cast<std::size_t>(f)][static_cast<std::size_t>(la)]) continue;
            EXPECT_FALSE(seq.is_missing(f, la)) << "hidden from " << from << ", lost again at frame " << f;
        }
    }
    EXPECT_GE(on_time, 3);
}

// While the head is hidden, a magenta point (a hand waving above it) sits 25 cm above
// where the head is: inside the gate the head is looked for in, but at the wrong distance from
// the neck, whose distance to the head the tracker has learnt is fixed.
TEST(MarkerTracker, AMarkerFoundAgainMustKeepItsDistanceToItsBone) {
    WalkSettings s;
    const int head = index_of("head");
    Scenario sc = make_scenario(s, 120, {{"head", 60, 90}}, 21);
    for (int f = 62; f <= 90; ++f) {
        FramePoint hand;
        hand.position = sc.truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(head)] + Eigen::Vector3d(0.05, 0.25, 0.0);
        hand.colour_class = walk_markers()[static_cast<std::size_t>(head)].colour;
        hand.depth_resolution_m = 0.10;
        hand.confidence = 0.9;
        sc.points[static_cast<std::size_t>(f)].push_back(hand);
    }
    const MarkerSequence seq = track_take(walk_tracker_model(), sc.points, TrackerOptions{});
    const Score r = score(sc, seq);  // fails the test on any wrong label
    EXPECT_EQ(r.wrong, 0);
    EXPECT_EQ(r.hidden_labelled, 0);  // the hand was never taken for the head
    int head_after = 0;               // found again once it shows
    for (int f = 95; f < 120; ++f) head_after += !seq.is_missing(f, head);
    EXPECT_GE(head_after, 20);

    // Without the learnt distances and the body check (the head's bone to the neck) the hand
    // is taken for the head.
    TrackerOptions no_rigid;
    no_rigid.rigid_min_frames = 0;
    no_rigid.body_check.enabled = false;
    const MarkerSequence loose = track_take(walk_tracker_model(), sc.points, no_rigid);
    int hand_as_head = 0;
    for (int f = 62; f <= 90; ++f) hand_as_head += !loose.is_missing(f, head);
    EXPECT_GT(hand_as_head, 5);
}

// A body standing still with a hand resting by its hip, so that hip and wrist keep their distance
// for 38 frames as if on one bone; then the hip is hidden for 5 frames while the forearm swings. The
// hip must be taken again when it shows: one pair off its bone breaking does not refuse it.
TEST(MarkerTracker, HipFoundAgainAfterAHandRestingByItMovesAway) {
    WalkSettings s;
    const std::vector<Eigen::Vector3d> pose = synthetic_walk(1, s)[0];
    const int hip = index_of("r_hip"), wrist = index_of("r_wrist");
    const std::vector<int> colours = paper15_colours();
    std::mt19937 rng(5);
    std::normal_distribution<double> n8(0, 0.008);
    std::vector<std::vector<FramePoint>> frames;
    for (int f = 0; f < 90; ++f) {
        std::vector<FramePoint> points;
        for (std::size_t m = 0; m < pose.size(); ++m) {
            if (static_cast<int>(m) == hip && f >= 38 && f <= 42) continue;
            FramePoint p;
            p.position = pose[m] + Eigen::Vector3d(n8(rng), n8(rng), n8(rng));
            if (static_cast<int>(m) == wrist) {
                // The forearm swings forward about the elbow while the hip is hidden (the elbow to
                // wrist bone kept), a quarter turn over those 5 frames, then stays.
                const double turn = 1.5707963 * std::clamp((f - 37) / 5.0, 0.0, 1.0);
                const Eigen::Vector3d elbow = pose[static_cast<std::size_t>(index_of("r_elbow"))];
                p.position += (Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitX()) * (pose[m] - elbow) + elbow) - pose[m];
            }
            p.colour_class = colours[m];
            p.depth_resolution_m = 0.10;
            p.confidence = 0.9;
            points.push_back(p);
        }
        frames.push_back(points);
    }
    const MarkerSequence seq = track_take(walk_tracker_model(), frames);
    int found = 0;
    for (int f = 43; f < 90; ++f)
        if (!seq.is_missing(f, hip) && (seq.at(f, hip).cast<double>() - pose[static_cast<std::size_t>(hip)]).norm() < 0.05) ++found;
    std::printf("  hip found again in %d of 47 frames after it shows\n", found);
    // Refused while the wrist pair broke, the hip was lost for the first 2 frames here; on CMU
    // 131_01 side-on, where the wrist stayed tracked, for the rest of the take.
    EXPECT_EQ(found, 47);
}

// Side-on to the cameras, the far arm and leg, the pelvis and both hips are hidden for the
// whole take (8 of 16 markers seen, as on a rendered side-on bow): the tracker must still
// start, mid-step, from what is seen, and keep the yellow neck off the hidden yellow pelvis.
TEST(MarkerTracker, StartsSideOnWithHalfTheBodyHidden) {
    const std::vector<const char*> hidden = {"pelvis", "l_shoulder", "l_elbow", "l_wrist", "l_hip", "l_knee", "l_ankle", "r_hip"};
    unsigned seed = 40;
    for (double rate : {30.0, 3.0})
        for (double heading : {M_PI / 2, -M_PI / 2, 2.1}) {
            const Scenario sc = hidden_for_the_take(hidden, rate, heading, ++seed);
            TrackerOptions options;
            options.rate = rate;
            const MarkerSequence seq = track_take(walk_tracker_model(), sc.points, options);
            int first = 0;
            for (int m = 0; m < 16; ++m) first += !seq.is_missing(0, m);
            const Score judged = score(sc, seq, false);
            const std::string cell = std::to_string(int(rate)) + " fps, heading " + std::to_string(heading);
            std::printf("%s: %d labelled in the first frame; %d of %d labelled wrong, %d of %d seen labelled, %d of %d "
                        "hidden samples given a point\n",
                        cell.c_str(), first, judged.wrong, judged.labelled, judged.labelled, judged.visible,
                        judged.hidden_labelled, judged.hidden);
            EXPECT_GE(first, 7) << cell;
            EXPECT_LE(judged.wrong, 0.005 * judged.labelled) << cell;
            EXPECT_GE(judged.labelled, 0.96 * judged.visible) << cell;
            // The scenario's one false point a frame near the body may land in a never-seen
            // marker's gate; a hidden marker on a seen one's point would be far more often.
            EXPECT_LE(judged.hidden_labelled, 0.04 * judged.hidden) << cell;
        }
}

// Side-on with the near shoulder hidden behind the raised arm and the far side of the body
// hidden (a turn seen from the side): on the limb-colour suit the shoulder, elbow and wrist are
// one colour, and the hidden shoulder must not take its elbow's point (chest to elbow is about
// as long as the learnt chest to shoulder once that swap has been learnt). The trunk placed on
// the other trunk labels, without the one that spoils their fit, shows where it cannot be.
TEST(MarkerTracker, AHiddenShoulderDoesNotTakeItsElbowsPoint) {
    const std::vector<const char*> hidden = {"r_shoulder", "l_shoulder", "l_elbow", "l_wrist", "l_hip", "l_knee", "l_ankle"};
    const int shoulder = index_of("r_shoulder");
    unsigned seed = 70;
    for (double rate : {30.0, 10.0, 3.0})
        for (double heading : {M_PI / 2, 2.1}) {
            const Scenario sc = hidden_for_the_take(hidden, rate, heading, ++seed, limb_colours());
            const int frames = static_cast<int>(sc.truth.size());
            TrackerOptions options;
            options.rate = rate;
            const MarkerSequence seq = track_take(walk_tracker_model(limb_colours()), sc.points, options);
            int on_a_point = 0;
            for (int f = 0; f < seq.frame_count(); ++f) on_a_point += !seq.is_missing(f, shoulder);
            const Score judged = score(sc, seq, false);
            const std::string cell = std::to_string(int(rate)) + " fps, heading " + std::to_string(heading);
            std::printf("%s: hidden r_shoulder on a point in %d of %d frames; %d of %d labelled wrong, %d of %d seen labelled\n",
                        cell.c_str(), on_a_point, frames, judged.wrong, judged.labelled, judged.labelled, judged.visible);
            EXPECT_LE(on_a_point, 0.03 * frames) << cell;
            EXPECT_LE(judged.wrong, 0.005 * judged.labelled) << cell;
            EXPECT_GE(judged.labelled, 0.96 * judged.visible) << cell;
        }
}
