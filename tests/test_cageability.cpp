// The cageability check (sim/cageability.hpp): its bounds hold for the loops the PR2 hand
// actually forms at many finger angles, it lets through what the hand does cage, and it rules
// out a neck thicker than any window and a hand that cannot close.

#include "cagebench/certificate/loop.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/cageability.hpp"

#include <gtest/gtest.h>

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

TEST(Cageability, TwoHandsAreNotChecked) {
  const Cageability c = cagebench::check_cageability(pr2(), 0.2, 2);
  EXPECT_EQ(c.verdict, CageabilityVerdict::kNotChecked);
  EXPECT_FALSE(c.ruled_out());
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
