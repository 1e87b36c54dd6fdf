// The cageability check (sim/cageability.hpp): its bounds hold for the loops the PR2 hand
// actually forms at many finger angles, it lets through what the hand does cage, and it rules
// out a neck thicker than any window and a hand that cannot close; for two hands, features whose
// d no loop can undercut, and not a neck that two opposed hands do close around.

#include "cagebench/certificate/loop.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/cageability.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace {

using cagebench::Cageability;
using cagebench::CageabilityVerdict;
using cagebench::GripperModel;
using cagebench::GripperPose;
using cagebench::Loop;
using cagebench::Polyline;
using cagebench::Vec3;

const GripperModel& pr2() {
  static const GripperModel model = cagebench::load_gripper(cagebench::default_gripper_path());
  return model;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
  return (p - (a + t * d)).norm();
}

// Even-odd test in the plane z = 0 against the closed polygon `loop` (last point joined to the
// first).
bool inside(const Polyline& loop, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Vec3 &a = loop[i], &b = loop[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// The largest dist(x, tool curve) over grid points x inside the one-hand loop at phi (palm
// frame), on a 0.5 mm grid: a value the loop attains.
double measured_window_reach(const GripperModel& model, double phi) {
  GripperPose pose;
  pose.phi = phi;
  const Polyline tool = cagebench::caging_loop(model, pose).tools.front();
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Vec3& p : tool) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  double best = 0;
  for (double x = x0; x <= x1; x += 5e-4)
    for (double y = y0; y <= y1; y += 5e-4) {
      if (!inside(tool, x, y)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i + 1 < tool.size(); ++i)
        d = std::min(d, point_segment_distance(Vec3(x, y, 0), tool[i], tool[i + 1]));
      best = std::max(best, d);
    }
  return best;
}

TEST(Cageability, SpeedBoundIsAtLeastTheMeasuredSpeed) {
  EXPECT_GE(cagebench::box_speed_bound(pr2()), pr2().max_point_speed);
  EXPECT_LT(cagebench::box_speed_bound(pr2()), 4 * pr2().max_point_speed);
}

TEST(Cageability, SpeedBoundHoldsForEveryPackagedHand) {
  // The parallel-jaw gripper's fingers slide (prismatic joints), the three-finger hand's curl.
  for (const char* file :
       {"pr2_gripper.urdf.json", "parallel_jaw.urdf.json", "three_finger.urdf.json"}) {
    const GripperModel model =
        cagebench::load_gripper(std::string(CAGEBENCH_SOURCE_DIR) + "/robots/" + file);
    EXPECT_GT(model.max_point_speed, 0) << file;
    // max_point_speed is a central difference: 1e-6 relative allows for its rounding.
    EXPECT_GE(cagebench::box_speed_bound(model) * (1 + 1e-6), model.max_point_speed) << file;
  }
}

TEST(Cageability, ThinNecksThePr2CagesPass) {
  // The packaged scenes' necks: dumbbell 3.7 mm, queen 7.7 mm; the PR2 cages both.
  for (double epsilon : {0.002, 0.0037, 0.0077, 0.015})
    EXPECT_EQ(cagebench::check_cageability(pr2(), epsilon, 1).verdict,
              CageabilityVerdict::kPossible)
        << epsilon;
}

TEST(Cageability, TheWindowCheckAloneLeavesTwoHandsUnchecked) {
  const Cageability c = cagebench::check_cageability(pr2(), 0.2, 2);
  EXPECT_EQ(c.verdict, CageabilityVerdict::kNotChecked);
  EXPECT_FALSE(c.ruled_out());
}

// Two hands are bounded by the loop's size against d: a neck whose d is not above its epsilon and
// a fork whose d is not above sqrt(8/3) epsilon are ruled out, with their figures; just above,
// they are not.
TEST(Cageability, TwoHandsRuleOutAFeatureWhoseDNoLoopCanUndercut) {
  const Cageability neck =
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, 0.04, 0.035, 2);
  ASSERT_EQ(neck.verdict, CageabilityVerdict::kLoopTooWide);
  EXPECT_TRUE(neck.ruled_out());
  EXPECT_DOUBLE_EQ(neck.loop_size, 0.04);
  EXPECT_DOUBLE_EQ(neck.d, 0.035);
  EXPECT_EQ(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, 0.04, 0.041, 2).verdict,
      CageabilityVerdict::kPossible);

  const Cageability fork =
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kDoubleFork, 0.03, 0.048, 2);
  ASSERT_EQ(fork.verdict, CageabilityVerdict::kLoopTooWide);
  EXPECT_NEAR(fork.loop_size, 0.03 * std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_EQ(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kDoubleFork, 0.03, 0.0495, 2)
          .verdict,
      CageabilityVerdict::kPossible);
  // A feature without a claimed d (the certificate measures its own) is never ruled out by it.
  EXPECT_FALSE(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, 0.04, 0, 2).ruled_out());
  // The same bound holds for one hand, before its window check.
  EXPECT_EQ(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, 0.01, 0.009, 1).verdict,
      CageabilityVerdict::kLoopTooWide);
}

// The fork bound diam(S(l)) >= sqrt(8/3) max dist(x, tool curves) over x in S(l) holds for the
// loops the hand forms.
TEST(Cageability, EveryLoopSpansAtLeastTheForkBound) {
  for (int i = 0; i <= 20; ++i) {
    GripperPose pose;
    pose.phi = pr2().phi_min + (pr2().phi_max - pr2().phi_min) * i / 20;
    const Polyline tool = cagebench::caging_loop(pr2(), pose).tools.front();
    double diam = 0;
    for (const Vec3& a : tool)
      for (const Vec3& b : tool) diam = std::max(diam, (a - b).norm());
    EXPECT_GE(diam, std::sqrt(8.0 / 3.0) * measured_window_reach(pr2(), pose.phi)) << pose.phi;
  }
}

// Why two hands get no bound from their size: two open PR2 hands facing each other across a
// disc of radius 150 mm (three times what one hand's window could ever hold), their pad corners
// just outside it, form a loop around its centre whose tool curves stay 150 mm clear of the centre
// while both joins reach less than 150 mm. The check lets such a neck through for two hands and
// rules it out for one.
TEST(Cageability, TwoOpposedHandsCloseAroundADiscOfAnyRadius) {
  const double epsilon = 0.15;
  GripperPose a, b;
  a.phi = b.phi = pr2().phi_max;
  // The fingertips' reach along the palm's x axis, and how far apart the pads are there.
  a.palm.translation() = Vec3(-1, 0, 0);
  b.palm.linear() = Eigen::AngleAxisd(3.14159265358979323846, Vec3::UnitZ()).toRotationMatrix();
  b.palm.translation() = Vec3(1, 0, 0);
  const Loop far = cagebench::two_hand_loop(pr2(), a, b);
  double tip = -1e9, half_gap = 0;
  for (const Vec3& p : far.tools.front()) {
    if (p.x() + 1 > tip) tip = p.x() + 1;
  }
  for (const Vec3& p : far.tools.front())
    if (std::abs(p.x() + 1 - tip) < 1e-9) half_gap = std::max(half_gap, std::abs(p.y()));
  ASSERT_GT(half_gap, 0.02);
  ASSERT_LT(half_gap, epsilon);
  const double s = tip + 1.001 * std::sqrt(epsilon * epsilon - half_gap * half_gap);
  a.palm.translation() = Vec3(-s, 0, 0);
  b.palm.translation() = Vec3(s, 0, 0);
  const Loop loop = cagebench::two_hand_loop(pr2(), a, b);
  ASSERT_EQ(loop.tools.size(), 2u);
  double clearance = std::numeric_limits<double>::infinity();
  Polyline polygon;
  for (const Polyline& tool : loop.tools) {
    for (std::size_t i = 0; i + 1 < tool.size(); ++i)
      clearance = std::min(clearance, point_segment_distance(Vec3::Zero(), tool[i], tool[i + 1]));
    polygon.insert(polygon.end(), tool.begin(), tool.end());
  }
  EXPECT_GE(clearance, epsilon);
  EXPECT_LT(cagebench::gap_reach(loop), epsilon);
  EXPECT_TRUE(inside(polygon, 0, 0));
  EXPECT_EQ(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, epsilon, 2 * epsilon, 2)
          .verdict,
      CageabilityVerdict::kPossible);
  EXPECT_TRUE(
      cagebench::check_cageability(pr2(), cagebench::FeatureKind::kNeck, epsilon, 2 * epsilon, 1)
          .ruled_out());
}

TEST(Cageability, ANeckThickerThanAnyWindowIsRuledOutWithASoundFigure) {
  const Cageability c = cagebench::check_cageability(pr2(), 0.08, 1);
  ASSERT_EQ(c.verdict, CageabilityVerdict::kWindowTooSmall);
  EXPECT_TRUE(c.ruled_out());
  EXPECT_LT(c.window_reach, 0.08);
  // The bound holds for the loops the hand really forms, at every finger angle tried.
  double measured = 0;
  for (int i = 0; i <= 40; ++i) {
    const double phi = pr2().phi_min + (pr2().phi_max - pr2().phi_min) * i / 40;
    measured = std::max(measured, measured_window_reach(pr2(), phi));
  }
  EXPECT_GE(c.window_reach, measured);
  EXPECT_GT(measured, 0.01);  // the open window holds a point a centimetre clear
}

TEST(Cageability, TheSmallestEpsilonRuledOutLiesAboveWhatTheWindowHolds) {
  // Bisect the epsilon at which the check starts ruling out: the hand's real windows reach less.
  double lo = 0.005, hi = 0.08;
  for (int i = 0; i < 12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cagebench::check_cageability(pr2(), mid, 1).ruled_out() ? hi : lo) = mid;
  }
  double measured = 0;
  for (int i = 0; i <= 40; ++i) {
    const double phi = pr2().phi_min + (pr2().phi_max - pr2().phi_min) * i / 40;
    measured = std::max(measured, measured_window_reach(pr2(), phi));
  }
  EXPECT_GE(hi, measured);
  EXPECT_LT(hi, 2 * measured + 0.01);  // and the check is not vacuous
}

TEST(Cageability, AHandThatCannotCloseIsRuledOutByItsGap) {
  GripperModel model = pr2();
  model.phi_min = 0.4;  // pads at least about 7 cm apart
  const double epsilon = 0.02;
  const Cageability c = cagebench::check_cageability(model, epsilon, 1);
  ASSERT_EQ(c.verdict, CageabilityVerdict::kGapTooWide);
  EXPECT_GE(c.gap_reach, epsilon);
  // The lower bounds hold for the loops formed.
  for (int i = 0; i <= 20; ++i) {
    GripperPose pose;
    pose.phi = model.phi_min + (model.phi_max - model.phi_min) * i / 20;
    const Loop loop = cagebench::caging_loop(model, pose);
    EXPECT_GE(cagebench::gap_reach(loop), c.gap_reach) << pose.phi;
    EXPECT_GE(cagebench::longest_gap(loop), c.gap) << pose.phi;
  }
}

}  // namespace
