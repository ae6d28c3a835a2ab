// Points the labeller could not place are kept as unlabelled trajectories (*1, *2, ...), as
// Vicon and Qualisys write them.
#include <gtest/gtest.h>

#include "huecap/error.hpp"
#include "huecap/track/unlabelled_points.hpp"
#include "labelled_scenario.hpp"

using namespace huecap;
using namespace huecap::test;

namespace {

FramePoint at(double x, double y, double z, double confidence = 0.8) {
    FramePoint p;
    p.position = {x, y, z};
    p.confidence = confidence;
    return p;
}

}  // namespace

TEST(UnlabelledPoints, NearPointsJoinOneTrajectoryFarOnesStartAnother) {
    UnlabelledPoints u(0.15);
    u.add_frame({at(0, 1, 0), at(1, 1, 0)});
    u.add_frame({at(1.05, 1, 0), at(0.04, 1, 0)});  // both moved a little, listed the other way round
    u.add_frame({});                                 // nothing left over
    u.add_frame({at(0.05, 1, 0), at(3, 0, 0)});      // after a frame without: a new trajectory each
    ASSERT_EQ(u.frames(), 4);
    EXPECT_EQ(u.samples(), 6);
    ASSERT_EQ(u.trajectories(), 4);
    EXPECT_NEAR(u.at(1, 0).x(), 0.04f, 1e-6);
    EXPECT_NEAR(u.at(1, 1).x(), 1.05f, 1e-6);
    EXPECT_FALSE(u.at(2, 0).allFinite());
    EXPECT_FALSE(u.at(3, 0).allFinite());

    MarkerSequence seq;
    seq.names = {"pelvis"};
    seq.rate = 30;
    seq.resize(4);
    u.append_to(seq);
    ASSERT_EQ(seq.marker_count(), 5);
    EXPECT_EQ(seq.names[1], "*1");
    EXPECT_EQ(seq.names[4], "*4");
    for (int m = 1; m < 5; ++m) EXPECT_EQ(seq.names[static_cast<std::size_t>(m)][0], '*');
    EXPECT_NEAR(seq.at(1, 2).x(), 1.05f, 1e-6);
    EXPECT_NEAR(seq.residuals[static_cast<std::size_t>(1 * 5 + 2)], 0.8f, 1e-6);
    EXPECT_TRUE(seq.is_missing(0, 0));  // the labelled column is untouched (it had no samples)

    MarkerSequence short_seq;
    short_seq.names = {"pelvis"};
    short_seq.resize(3);
    EXPECT_THROW(u.append_to(short_seq), Error);
}
