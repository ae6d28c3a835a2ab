// Unlabelled tracks taken back: a family of noisy synthetic takes in which the right ankle's
// label is lost for a second after frame 40, its samples left as three unlabelled tracks,
// beside two decoys (a ghost that follows the left ankle 20 cm off, a duplicate of the right
// knee). The ankle must get exactly its own samples back, the decoys none, and the knee above
// it must follow the truth there as it does where the label was never lost.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "huecap/solve/solve.hpp"
#include "huecap/solve/unlabelled_tracks.hpp"
#include "synthetic_take.hpp"

using namespace huecap;

namespace {

// Adds an empty unlabelled column named `name` and returns its index.
int add_column(MarkerSequence& m, const std::string& name) {
    MarkerSequence out = m;
    out.names.push_back(name);
    out.resize(m.frame_count());
    for (int f = 0; f < m.frame_count(); ++f)
        for (int i = 0; i < m.marker_count(); ++i) out.at(f, i) = m.at(f, i);
    m = std::move(out);
    return m.marker_count() - 1;
}

double bend_rms_deg(const Clip& truth, const Clip& solved, int joint, const Eigen::Vector3d& axis, int first, int last) {
    double sq = 0;
    for (int f = first; f <= last; ++f)
        sq += std::pow(hinge_angle(solved.rotation(f, joint), axis) - hinge_angle(truth.rotation(f, joint), axis), 2);
    return std::sqrt(sq / (last - first + 1)) * 180 / M_PI;
}

}  // namespace

TEST(UnlabelledTracks, LostLabelIsTakenBackAndDecoysAreLeft) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    const int knee = t.skeleton.find("r_knee");
    const int lost_first = 40, lost_last = 69;
    for (unsigned seed : {1u, 2u, 3u}) {
        test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 150, 30.0, seed, 0.005, 20 + seed);
        MarkerSequence& m = take.markers;
        const MarkerSequence labelled = m;
        const int ankle = m.find("r_ankle"), other_ankle = m.find("l_ankle"), knee_marker = m.find("r_knee");
        const int parts[3] = {add_column(m, "*1"), add_column(m, "*2"), add_column(m, "*3")};
        const int ghost = add_column(m, "*4"), duplicate = add_column(m, "*5");
        for (int f = lost_first; f <= lost_last; ++f) {
            m.at(f, parts[(f - lost_first) * 3 / (lost_last - lost_first + 1)]) = m.at(f, ankle);
            m.at(f, ankle) = missing_position();
            m.at(f, ghost) = m.at(f, other_ankle) + Eigen::Vector3f(0.2f, 0.0f, 0.0f);
            if (f < lost_first + 10) m.at(f, duplicate) = m.at(f, knee_marker) + Eigen::Vector3f(0.005f, 0.0f, 0.0f);
        }
        MarkerSequence adopted = m;
        const std::vector<AdoptedTrack> runs = adopt_unlabelled_tracks(adopted);
        ASSERT_EQ(runs.size(), 3u) << "seed " << seed;
        for (const auto& r : runs) EXPECT_EQ(r.marker, "r_ankle");
        for (int f = lost_first; f <= lost_last; ++f) {
            EXPECT_EQ(adopted.at(f, ankle), labelled.at(f, ankle)) << "frame " << f;
            EXPECT_FALSE(adopted.is_missing(f, ghost));
            for (int part : parts) EXPECT_TRUE(adopted.is_missing(f, part));
        }
        EXPECT_EQ(adopted.missing_count(duplicate), m.missing_count(duplicate));

        auto knee_error = [&](bool adopt) {
            SolveOptions o = test::random_motion_options();
            o.unlabelled.enabled = adopt;
            const SolveResult s = solve_markers(m, take.set, t, o);
            return bend_rms_deg(take.truth, s.clip, knee, t.hinges[knee]->axis, lost_first, lost_last);
        };
        SolveOptions o = test::random_motion_options();
        const double never_lost = bend_rms_deg(take.truth, solve_markers(labelled, take.set, t, o).clip, knee,
                                               t.hinges[knee]->axis, lost_first, lost_last);
        const double taken_back = knee_error(true), left_out = knee_error(false);
        std::printf("seed %u: knee bend RMS while the label is lost %.2f deg with the tracks taken back, %.2f without "
                    "(%.2f with the label never lost)\n", seed, taken_back, left_out, never_lost);
        EXPECT_LT(taken_back, never_lost + 0.2);
        EXPECT_LT(taken_back, 0.5 * left_out);
    }
}

TEST(UnlabelledTracks, NothingToTakeBackLeavesTheTakeAlone) {
    const SkeletonTemplate t = find_skeleton_template("paper15");
    test::ClosedLoopTake take = test::noisy_closed_loop(t, t.skeleton, 60, 30.0, 4, 0.005, 4);
    MarkerSequence m = take.markers;
    const int ghost = add_column(m, "*1");
    for (int f = 0; f < 60; ++f) m.at(f, ghost) = m.at(f, 0) + Eigen::Vector3f(0.0f, 0.5f, 0.3f);
    const MarkerSequence before = m;
    EXPECT_TRUE(adopt_unlabelled_tracks(m).empty());  // no marker is missing: nothing may take it
    EXPECT_EQ(m.positions, before.positions);
}
