// Certificates of long loops: the diameter of S(l) by branch and bound equals the one comparing
// every pair, the tool simplification keeps its Hausdorff bound, and the reach bound of a long
// loop stays sound and gives the verdict a short loop of the same shape gets.

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/loop_hull.hpp"
#include "cagebench/certificate/loop_reach.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using cagebench::Loop;
using cagebench::Polyline;
using cagebench::Vec3;

Polyline circle(const Vec3& centre, double radius, int n) {
  Polyline c;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    c.push_back(centre + radius * Vec3(std::cos(t), std::sin(t), 0));
  }
  return c;
}

double brute_force_diameter(const std::vector<Vec3>& v) {
  double best = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      best = std::max(best, (v[i] - v[j]).squaredNorm());
  return std::sqrt(best);
}

TEST(LongLoops, DiameterIsTheLargestPairwiseDistanceOfTheHullCorners) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Polyline points;
    const int n = 50 + 40 * trial;
    for (int i = 0; i < n; ++i) {
      Vec3 p(normal(random), normal(random), normal(random));
      // Round shapes (all corners nearly as far apart) and elongated ones.
      points.push_back(trial % 2 ? Vec3(p.normalized()) : Vec3(p.cwiseProduct(Vec3(3, 1, 0.2))));
    }
    const cagebench::LoopHull hull(points);
    EXPECT_EQ(hull.diameter(), brute_force_diameter(hull.vertices())) << "trial " << trial;
  }
  // Flat hulls (rotating calipers): exactly coplanar points of a tilted plane, dyadic so that
  // z = x / 2 + y / 4 has no rounding.
  std::uniform_int_distribution<int> grid(-1024, 1024);
  for (int trial = 0; trial < 20; ++trial) {
    Polyline points;
    for (int i = 0; i < 30 + 30 * trial; ++i) {
      const double x = grid(random) / 1024.0, y = grid(random) / 256.0;
      points.push_back(trial % 2 ? Vec3(x, y, x / 2 + y / 4) : Vec3(y, x / 2 + y / 4, x));
    }
    const cagebench::LoopHull hull(points);
    ASSERT_EQ(hull.dimension(), 2);
    EXPECT_EQ(hull.diameter(), brute_force_diameter(hull.vertices())) << "flat trial " << trial;
  }
  const cagebench::LoopHull flat(circle(Vec3(1, 2, 3), 0.5, 5001));
  EXPECT_EQ(flat.dimension(), 2);
  EXPECT_EQ(flat.diameter(), brute_force_diameter(flat.vertices()));
}

TEST(LongLoops, SimplifiedToolsLieWithinTheirErrorOfTheOriginalBothWays) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  Polyline tool;
  for (int i = 0; i <= 20000; ++i) {
    const double t = 4 * M_PI * i / 20000;
    tool.push_back(Vec3(std::cos(t), std::sin(t), 0.1 * t) + Vec3(jitter(random), 0, 0));
  }
  const double tolerance = 1e-3;
  const cagebench::SimplifiedTools simple =
      cagebench::simplify_tools({tool, {Vec3(5, 5, 5)}}, tolerance);
  ASSERT_EQ(simple.tools.size(), 2u);
  const Polyline& kept = simple.tools[0];
  EXPECT_LT(kept.size(), tool.size() / 10);
  EXPECT_EQ(kept.front(), tool.front());
  EXPECT_EQ(kept.back(), tool.back());
  EXPECT_EQ(simple.tools[1], Polyline{Vec3(5, 5, 5)});
  EXPECT_LE(simple.error, tolerance * (1 + 1e-9));
  // Every original point near the simplified curve, every point of the simplified curve (its
  // vertices and chord middles) near the original one.
  for (const Vec3& p : tool) EXPECT_LE(cagebench::point_polyline_distance(p, kept), simple.error);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i)
    for (double t : {0.0, 0.25, 0.5, 0.75})
      EXPECT_LE(cagebench::point_polyline_distance(kept[i] + t * (kept[i + 1] - kept[i]), tool),
                simple.error);
}

TEST(LongLoops, ReachBoundOfALongCircleIsSoundAndTight) {
  const double radius = 0.03;
  const Loop loop = cagebench::plain_loop(circle(Vec3(0.1, 0.2, 0.3), radius, 100000));
  ASSERT_GT(cagebench::gamma_segments(loop).size(), cagebench::kReachSimplifyAbove);
  const cagebench::LoopHull hull(cagebench::loop_points(loop));
  const double tolerance = 1e-3 * hull.diameter();
  const cagebench::ReachBound bound = cagebench::loop_reach_bound(loop, hull, tolerance);
  // rho of the 100000-gon is the distance from its centre to its edges.
  const double rho = radius * std::cos(M_PI / 100000);
  EXPECT_GE(bound.upper, rho);
  EXPECT_LE(bound.upper, rho + tolerance);
  EXPECT_LE(bound.lower, rho);
  EXPECT_GE(bound.lower, rho - tolerance);
  EXPECT_LE(bound.lower,
            cagebench::distance_to_segments(bound.farthest, cagebench::gamma_segments(loop)));
}

// The procedural dumbbell (R = 0.05, r = 0.015) and its bar's neck, d = R, epsilon = r.
struct Dumbbell {
  cagebench::SurfaceMesh mesh;
  Vec3 low, high, middle;
};

const Dumbbell& dumbbell() {
  static const Dumbbell d = [] {
    Dumbbell out;
    out.mesh = cagebench::make_procedural("dumbbell", {{"R", 0.05}, {"r", 0.015}}).mesh;
    const cagebench::Box box = cagebench::bounding_box(out.mesh);
    out.middle = box.center();
    out.low = Vec3(out.middle.x(), out.middle.y(), box.min.z() + 0.05);
    out.high = Vec3(out.middle.x(), out.middle.y(), box.max.z() - 0.05);
    return out;
  }();
  return d;
}

cagebench::Neck bar_neck() {
  cagebench::Neck neck;
  for (int i = 0; i <= 40; ++i)
    neck.path.push_back(dumbbell().low + (dumbbell().high - dumbbell().low) * (i / 40.0));
  neck.d = 0.05;
  neck.epsilon = 0.015;
  return neck;
}

TEST(LongLoops, ALongLoopGetsTheVerdictOfAShortOneOfTheSameShape) {
  const cagebench::SurfaceQueries queries(dumbbell().mesh);
  for (double radius : {0.03, 0.06}) {
    const cagebench::Certificate short_loop = cagebench::verify_neck(
        queries, cagebench::plain_loop(circle(dumbbell().middle, radius, 256)), bar_neck());
    const cagebench::Certificate long_loop = cagebench::verify_neck(
        queries, cagebench::plain_loop(circle(dumbbell().middle, radius, 50000)), bar_neck());
    EXPECT_EQ(short_loop.verdict, long_loop.verdict) << "radius " << radius;
    EXPECT_TRUE(short_loop.theorem == long_loop.theorem) << "radius " << radius;
    EXPECT_NEAR(long_loop.diam_S, 2 * radius, 1e-12);
    EXPECT_GE(long_loop.rho, radius * std::cos(M_PI / 50000));
  }
}

}  // namespace

namespace {

// A loop of many short tools (1600 pieces of a circle, a gap after each): gap_reach through the
// segment hierarchy equals the bound comparing every segment.
TEST(LongLoops, GapReachOfManyToolsMatchesTheDirectBound) {
  const Polyline points = circle(Vec3(0.1, 0.2, 0.3), 0.05, 4800);
  Loop loop;
  for (std::size_t i = 0; i + 2 < points.size(); i += 3)
    loop.tools.push_back({points[i], points[i + 1]});  // then a gap to the next piece
  const std::vector<cagebench::Segment> gamma = cagebench::gamma_segments(loop);
  const std::vector<cagebench::Segment> gaps = cagebench::gap_segments(loop);
  ASSERT_GT(65.0 * gaps.size() * gamma.size(), cagebench::kGapReachDirectAbove);
  double direct = 0;
  for (const cagebench::Segment& gap : gaps) {
    double farthest = 0;
    for (int i = 0; i <= 64; ++i)
      farthest = std::max(
          farthest, cagebench::distance_to_segments(gap.a + (i / 64.0) * (gap.b - gap.a), gamma));
    direct = std::max(
        direct, std::min(gap.length() / 2, farthest + gap.length() / 128) + 1e-9 * gap.length());
  }
  EXPECT_NEAR(cagebench::gap_reach(loop), direct, 1e-15);
  EXPECT_GT(direct, 0);
}

}  // namespace
