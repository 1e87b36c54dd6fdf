// The closest points of two segments (geometry/segment_distance.hpp) against cases with known
// answers: skew perpendicular segments, parallel overlapping ones, an end point nearest, a
// segment shrunk to a point, crossing segments; and the distance is symmetric.

#include "cagebench/geometry/segment_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using cagebench::closest_segment_parameters;
using cagebench::segment_segment_distance;
using cagebench::Vec3;

TEST(SegmentDistance, SkewPerpendicularSegmentsMeetTheirCommonNormalAtTheMiddles) {
  const Vec3 p0(-1, 0, 0), p1(1, 0, 0), q0(0, -1, 2), q1(0, 1, 2);
  const auto [s, t] = closest_segment_parameters(p0, p1, q0, q1);
  EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(t, 0.5);
  EXPECT_DOUBLE_EQ(segment_segment_distance(p0, p1, q0, q1), 2.0);
}

TEST(SegmentDistance, ParallelOverlappingSegmentsAreTheirOffsetApart) {
  EXPECT_DOUBLE_EQ(
      segment_segment_distance(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1, 0), Vec3(3, 1, 0)), 1.0);
}

TEST(SegmentDistance, AnEndPointCanBeNearest) {
  // From (1, 0, 0) the line of q is nearest before q0, so both ends are the closest points.
  const Vec3 p0(0, 0, 0), p1(1, 0, 0), q0(2, 1, 0), q1(3, 5, 0);
  const auto [s, t] = closest_segment_parameters(p0, p1, q0, q1);
  EXPECT_DOUBLE_EQ(s, 1.0);
  EXPECT_DOUBLE_EQ(t, 0.0);
  EXPECT_DOUBLE_EQ(segment_segment_distance(p0, p1, q0, q1), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(segment_segment_distance(q0, q1, p0, p1), std::sqrt(2.0));
}

TEST(SegmentDistance, ASegmentShrunkToAPointGivesThePointsDistance) {
  const Vec3 point(0.25, 0, 3);
  EXPECT_DOUBLE_EQ(segment_segment_distance(point, point, Vec3(-1, 0, 0), Vec3(1, 0, 0)), 3.0);
  EXPECT_DOUBLE_EQ(segment_segment_distance(Vec3(-1, 0, 0), Vec3(1, 0, 0), point, point), 3.0);
  EXPECT_DOUBLE_EQ(segment_segment_distance(point, point, Vec3(0.25, 4, 3), Vec3(0.25, 4, 3)), 4.0);
}

TEST(SegmentDistance, CrossingSegmentsTouch) {
  EXPECT_NEAR(
      segment_segment_distance(Vec3(-1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(1, -1, 0)), 0.0,
      1e-15);
}

}  // namespace
