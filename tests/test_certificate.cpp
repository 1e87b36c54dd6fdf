// Certificates on the procedural dumbbell (R = 0.05, r = 0.015), whose neck is known exactly:
// the bar's axis from ball centre to ball centre, d = R, epsilon = r.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/loop_hull.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <tuple>

namespace {

using cagebench::Certificate;
using cagebench::Loop;
using cagebench::Polyline;
using cagebench::Vec3;
using cagebench::Verdict;

constexpr double kR = 0.05, kr = 0.015;

struct Dumbbell {
  cagebench::SurfaceMesh mesh;
  Vec3 low, high;  // ball centres
  double mid_z = 0;
};

const Dumbbell& dumbbell() {
  static const Dumbbell d = [] {
    Dumbbell out;
    out.mesh = cagebench::make_procedural("dumbbell", {{"R", kR}, {"r", kr}}).mesh;
    const cagebench::Box box = cagebench::bounding_box(out.mesh);
    const Vec3 c = box.center();
    out.low = Vec3(c.x(), c.y(), box.min.z() + kR);
    out.high = Vec3(c.x(), c.y(), box.max.z() - kR);
    out.mid_z = c.z();
    return out;
  }();
  return d;
}

const cagebench::SurfaceQueries& queries() {
  static const cagebench::SurfaceQueries q(dumbbell().mesh);
  return q;
}

cagebench::Neck bar_neck() {
  cagebench::Neck neck;
  const Dumbbell& d = dumbbell();
  for (int i = 0; i <= 40; ++i) neck.path.push_back(d.low + (d.high - d.low) * (i / 40.0));
  neck.d = kR;
  neck.epsilon = kr;
  return neck;
}

// A circle of `radius` about `centre` in the horizontal plane, as n points.
Polyline circle(const Vec3& centre, double radius, int n = 64, double from = 0, double to = 360) {
  Polyline c;
  const bool full = to - from >= 360;
  const int count = full ? n : n + 1;
  for (int i = 0; i < count; ++i) {
    const double t = (from + (to - from) * i / n) * M_PI / 180;
    c.push_back(centre + radius * Vec3(std::cos(t), std::sin(t), 0));
  }
  return c;
}

Vec3 bar_centre(double dx = 0) {
  const Dumbbell& d = dumbbell();
  return Vec3(d.low.x() + dx, d.low.y(), d.mid_z);
}

bool has_reason(const Certificate& c, const std::string& word) {
  for (const std::string& r : c.reasons)
    if (r.find(word) != std::string::npos) return true;
  return false;
}

TEST(Certificate, DumbbellIsAValidSolidWithTheExpectedBallCentres) {
  EXPECT_TRUE(cagebench::is_solid_surface(cagebench::analyze_mesh(dumbbell().mesh)));
  EXPECT_NEAR(queries().distance(dumbbell().low), kR, 1e-3);
  EXPECT_NEAR(queries().distance(bar_centre()), kr, 1e-3);
}

TEST(Certificate, CircleOfRadius002AroundTheBarIsCagedByTheorem2) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(), 0.02)), bar_neck());
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2");
  EXPECT_TRUE(c.reasons.empty());
  ASSERT_EQ(c.paths.size(), 1u);
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);
  EXPECT_NEAR(c.diam_S, 0.04, 1e-9);
  EXPECT_EQ(c.hull_dimension, 2);
  // d and epsilon are proven lower bounds: the claims or the first fraction of them that ball
  // tests prove on this mesh (which lies inside the analytic solid).
  EXPECT_LE(c.d, queries().distance(dumbbell().low));
  EXPECT_GE(c.d, 0.9 * kR);
  EXPECT_LE(c.epsilon, kr * std::cos(M_PI / 64));
  EXPECT_GE(c.epsilon, 0.75 * kr);
  EXPECT_NEAR(c.clearance, 0.02 - kr, 2e-4);
  EXPECT_FALSE(c.penetrates);
  EXPECT_TRUE(c.ends_outside_S);
  EXPECT_EQ(c.gap, 0);
  EXPECT_EQ(c.gap_reach, 0);
  // rho of a regular 64-gon of radius 0.02 is the distance from its centre to its edges; the
  // bound stops refining once it is below d, so it lies between the two.
  EXPECT_GE(c.rho, 0.02 * std::cos(M_PI / 64));
  EXPECT_LT(c.rho, c.d);
  EXPECT_LE(c.rho_lower, 0.02 * std::cos(M_PI / 64) + 1e-12);
}

// The hull's corners, faces and edges come in one canonical order, whatever order its points
// come in (CGAL's hull lists faces in an order that depends on memory addresses): the same loop
// gives the same augmentations in every run.
TEST(Certificate, LoopHullListsItsCornersAndFacesInOneOrder) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Polyline points;
  for (int i = 0; i < 60; ++i) points.push_back(Vec3(normal(rng), normal(rng), normal(rng)));
  Polyline shuffled = points;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const cagebench::LoopHull hull(points), again(shuffled);
  ASSERT_EQ(hull.dimension(), 3);
  EXPECT_EQ(hull.vertices(), again.vertices());
  EXPECT_EQ(hull.triangles(), again.triangles());
  EXPECT_TRUE(std::is_sorted(hull.triangles().begin(), hull.triangles().end()));
  for (std::size_t i = 1; i < hull.vertices().size(); ++i) {
    const Vec3 &p = hull.vertices()[i - 1], &q = hull.vertices()[i];
    EXPECT_LT(std::tie(p.x(), p.y(), p.z()), std::tie(q.x(), q.y(), q.z()));
  }
}

TEST(Certificate, ReachBoundOfTheRegular64GonIsTightWithoutADecision) {
  const Polyline polygon = circle(bar_centre(), 0.02);
  const cagebench::LoopHull hull(polygon);
  const auto gamma = cagebench::tool_segments(cagebench::plain_loop(polygon));
  const cagebench::ReachBound bound = hull.reach_bound(gamma, 1e-5);
  EXPECT_GE(bound.upper, 0.02 * std::cos(M_PI / 64));
  EXPECT_NEAR(bound.upper, 0.02 * std::cos(M_PI / 64), 2e-5);
  EXPECT_LE(bound.lower, 0.02 * std::cos(M_PI / 64) + 1e-12);
}

// A flat loop whose points are off their plane by rounding only (as two coplanar gripper hands
// give) has a 3D hull thinner than 1e-7 of its size; the reach is refined in its plane and the
// bound grows by the thickness, so it stays above every point of the hull.
TEST(Certificate, ReachBoundOfANearlyFlatLoopIsAsTightAsTheFlatOne) {
  Polyline flat = circle(Vec3::Zero(), 1.0, 40), rough = flat;
  const Vec3 tilt = Vec3(1, 2, 3).normalized();
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, tilt).toRotationMatrix();
  for (std::size_t i = 0; i < rough.size(); ++i) {
    flat[i] = rotation * flat[i];
    rough[i] = rotation * (rough[i] + Vec3(0, 0, (i % 3 == 0 ? 1e-12 : -1e-12)));
  }
  const cagebench::LoopHull flat_hull(flat), rough_hull(rough);
  ASSERT_EQ(rough_hull.dimension(), 3);
  const cagebench::ReachBound a =
      flat_hull.reach_bound(cagebench::tool_segments(cagebench::plain_loop(flat)), 1e-4);
  const cagebench::ReachBound b =
      rough_hull.reach_bound(cagebench::tool_segments(cagebench::plain_loop(rough)), 1e-4);
  EXPECT_GE(b.upper, std::cos(M_PI / 40) - 1e-9);
  EXPECT_NEAR(b.upper, a.upper, 2e-4);
  EXPECT_LE(b.lower, b.upper);
}

TEST(Certificate, CircleOfRadius003FailsTheorem2ButIsCagedByTheReachCondition) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(), 0.03)), bar_neck());
  EXPECT_NEAR(c.diam_S, 0.06, 1e-9);
  EXPECT_GT(c.diam_S, c.d);
  EXPECT_NEAR(c.rho, 0.03, 1e-4);
  EXPECT_GE(c.rho, 0.03 * std::cos(M_PI / 64));
  EXPECT_LT(c.rho, c.d);
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2 (reach)");
}

TEST(Certificate, CircleOfRadius006IsUndecidedBecauseRhoIsNotBelowD) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(), 0.06)), bar_neck());
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(c.reasons.size(), 1u);
  EXPECT_TRUE(has_reason(c, "reach"));
  EXPECT_GE(c.rho, 0.06 * std::cos(M_PI / 64));
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);  // linked, just too wide
}

TEST(Certificate, CircleBesideTheBarIsUndecidedWithLinkingNumberZero) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(0.05), 0.02)), bar_neck());
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(c.paths[0].lk, 0);
  EXPECT_FALSE(c.penetrates);
  EXPECT_TRUE(has_reason(c, "lk(l, p o -p_aug) = 0"));
  EXPECT_EQ(c.reasons.size(), 1u);
}

TEST(Certificate, CircleCuttingTheObjectIsUndecidedForPenetration) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(0.015), 0.02)), bar_neck());
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_TRUE(c.penetrates);
  EXPECT_EQ(c.clearance, 0);
  EXPECT_TRUE(has_reason(c, "O n Gamma"));
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);  // the only failing condition is the penetration
  EXPECT_EQ(c.reasons.size(), 1u);
}

// Two arcs of the circle of radius 0.02 around the bar; the gaps are chords of `gap_degrees`.
Loop two_tools(double gap_degrees) {
  const double g = gap_degrees / 2;
  Loop loop;
  loop.tools.push_back(circle(bar_centre(), 0.02, 32, g, 180 - g));
  loop.tools.push_back(circle(bar_centre(), 0.02, 32, 180 + g, 360 - g));
  return loop;
}

// Corollary 1 in its sharp form: every point of a gap is within half its length of the tool
// curves, so a gap up to twice epsilon keeps the thickened path out.
TEST(Certificate, AugmentedLoopWhoseGapExceedsEpsilonButNotItsReachIsCaged) {
  const Loop loop = two_tools(60);  // chord 2 * 0.02 * sin(30 deg) = 0.02 > epsilon = 0.015
  EXPECT_NEAR(cagebench::longest_gap(loop), 0.02, 1e-12);
  const Certificate c = cagebench::verify_neck(queries(), loop, bar_neck());
  EXPECT_TRUE(c.augmented);
  EXPECT_NEAR(c.gap, 0.02, 1e-12);
  EXPECT_GT(c.gap, c.epsilon);
  EXPECT_NEAR(c.gap_reach, 0.01, 1e-9);  // the chord's middle, half the chord from its ends
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2 with Corollary 1 (gap reach)");
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);
}

TEST(Certificate, ThePapersGapConditionRefusesAGapAboveEpsilonWhenAskedFor) {
  cagebench::CertificateOptions options;
  options.paper_gap = true;
  const Certificate c = cagebench::verify_neck(queries(), two_tools(60), bar_neck(), options);
  EXPECT_TRUE(c.paper_gap);
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2 with Corollary 1");
  ASSERT_EQ(c.reasons.size(), 1u);
  EXPECT_TRUE(has_reason(c, "as the paper states it"));
  const Certificate small = cagebench::verify_neck(queries(), two_tools(20), bar_neck(), options);
  EXPECT_EQ(small.verdict, Verdict::kCaged) << (small.reasons.empty() ? "" : small.reasons.front());
  EXPECT_EQ(cagebench::to_string(small.theorem), "Theorem 2 with Corollary 1");
}

TEST(Certificate, AugmentedLoopWhoseGapReachExceedsEpsilonIsUndecided) {
  const Loop loop = two_tools(120);  // chord 0.04 * sin(60 deg) = 0.0346: reach 0.0173 > 0.015
  const Certificate c = cagebench::verify_neck(queries(), loop, bar_neck());
  EXPECT_NEAR(c.gap, 0.04 * std::sin(M_PI / 3), 1e-12);
  EXPECT_NEAR(c.gap_reach, 0.02 * std::sin(M_PI / 3), 1e-9);
  EXPECT_GT(c.gap_reach, c.epsilon);
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_TRUE(has_reason(c, "Corollary 1"));
  EXPECT_EQ(c.reasons.size(), 1u);
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);
}

TEST(Certificate, GapReachIsHalfTheGapAwayFromOtherTools) {
  EXPECT_EQ(cagebench::gap_reach(cagebench::plain_loop(circle(bar_centre(), 0.02))), 0);
  EXPECT_NEAR(cagebench::gap_reach(two_tools(90)), 0.02 * std::sin(M_PI / 4), 1e-9);
  // A tool running above part of a gap brings that part closer: the gap (0,0)-(2,0) has the
  // tool (2,0.2)-(1,0.2) above its right half, so its farthest point is x = 0.52 (as far from
  // (0,0) as from (1,0.2)), not its middle. The bound is within half a sample spacing above it.
  Loop loop;
  loop.tools.push_back({Vec3(0, 0.2, 0), Vec3(0, 0, 0)});
  loop.tools.push_back({Vec3(2, 0, 0), Vec3(2, 0.2, 0), Vec3(1, 0.2, 0)});
  EXPECT_NEAR(cagebench::longest_gap(loop), 2.0, 1e-12);
  EXPECT_GE(cagebench::gap_reach(loop), 0.52 - 1e-9);
  EXPECT_LE(cagebench::gap_reach(loop), 0.52 + 1.0 / 64 + 1e-9);
}

TEST(Certificate, AugmentedLoopWithASmallGapIsCagedByTheorem2WithCorollary1) {
  const Loop loop = two_tools(20);  // chord 0.04 * sin(10 deg) = 0.0069 < 0.015
  const Certificate c = cagebench::verify_neck(queries(), loop, bar_neck());
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2 with Corollary 1");
  // rho is measured to the tools only: the gaps make it larger than for the closed circle.
  EXPECT_GT(c.rho, 0.02 * std::cos(M_PI / 64));
}

TEST(Certificate, EndPointInsideTheHullIsUndecided) {
  // A solid loop around the lower ball whose hull contains the ball centre: a zig-zag in z.
  Polyline zigzag = circle(dumbbell().low, 0.08, 32);
  for (std::size_t i = 0; i < zigzag.size(); ++i) zigzag[i].z() += (i % 2 ? 0.01 : -0.01);
  const Certificate c =
      cagebench::verify_neck(queries(), cagebench::plain_loop(zigzag), bar_neck());
  EXPECT_EQ(c.hull_dimension, 3);
  EXPECT_FALSE(c.ends_outside_S);
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_TRUE(has_reason(c, "first end point of p lies in S(l)"));
}

TEST(Certificate, BothAugmentationsLieOutsideTheHullAndGiveTheSameLinkingNumber) {
  const Polyline path = bar_neck().path;
  Polyline saddle;  // a non-planar loop around the bar
  for (int i = 0; i < 48; ++i) {
    const double t = 2 * M_PI * i / 48;
    saddle.push_back(bar_centre() +
                     Vec3(0.025 * std::cos(t), 0.025 * std::sin(t), 0.01 * std::cos(2 * t)));
  }
  const std::vector<Polyline> loops{circle(bar_centre(), 0.02), circle(bar_centre(0.05), 0.02),
                                    saddle, circle(bar_centre(), 0.06, 7)};
  int linked = 0;
  for (const Polyline& l : loops) {
    const cagebench::LoopHull hull(l);
    const auto scaled = hull.scaled_hull_augmentation(path.front(), path.back());
    const auto radial = hull.radial_augmentation(path.front(), path.back());
    ASSERT_TRUE(scaled && radial);
    EXPECT_FALSE(hull.meets_polyline(*scaled));
    EXPECT_FALSE(hull.meets_polyline(*radial));
    const auto a = cagebench::linking_number(l, cagebench::close_with_augmentation(path, *scaled));
    const auto b = cagebench::linking_number(l, cagebench::close_with_augmentation(path, *radial));
    ASSERT_FALSE(a.curves_intersect || b.curves_intersect);
    EXPECT_EQ(a.linking_number, b.linking_number);
    linked += a.linking_number != 0;
  }
  EXPECT_EQ(linked, 3);
}

TEST(Certificate, ScaledHullAugmentationWalksOnlyThePolytopesEdges) {
  // A zig-zag loop whose hull has two flat 12-cornered facets (its even and its odd corners).
  // CGAL triangulates each facet, and which diagonals it draws varies from run to run; a walk
  // along the polytope's own edges joins corners 1 (a lateral edge) or 2 (a rim edge) apart.
  constexpr int kCorners = 24;
  Polyline zigzag;
  for (int i = 0; i < kCorners; ++i) {
    const double t = 2 * M_PI * i / kCorners;
    zigzag.push_back(Vec3(0.03 * std::cos(t), 0.03 * std::sin(t), i % 2 ? 0.01 : -0.01));
  }
  const cagebench::LoopHull hull(zigzag);
  const auto walk = hull.scaled_hull_augmentation(Vec3(0.2, 0.001, 0.05), Vec3(-0.2, -0.001, 0.05));
  ASSERT_TRUE(walk);
  ASSERT_GE(walk->size(), 4u);
  const auto corner_index = [&](const Vec3& m) {
    const double t = std::atan2(m.y(), m.x());
    return static_cast<int>(std::lround(t / (2 * M_PI / kCorners)) + kCorners) % kCorners;
  };
  int steps = 0;
  for (std::size_t k = 1; k + 2 < walk->size(); ++k) {
    const int gap = std::abs(corner_index((*walk)[k]) - corner_index((*walk)[k + 1]));
    EXPECT_TRUE(std::min(gap, kCorners - gap) == 1 || std::min(gap, kCorners - gap) == 2)
        << "step " << k << " joins corners " << std::min(gap, kCorners - gap) << " apart";
    ++steps;
  }
  // Half way round the rim, 30 degrees an edge.
  EXPECT_EQ(steps, 6);
}

TEST(Certificate, RadialAugmentationIsUsedWhenAskedAndAgrees) {
  cagebench::CertificateOptions options;
  options.augmentation = cagebench::AugmentationMethod::kRadial;
  const Loop loop = cagebench::plain_loop(circle(bar_centre(), 0.02));
  const Certificate radial = cagebench::verify_neck(queries(), loop, bar_neck(), options);
  const Certificate scaled = cagebench::verify_neck(queries(), loop, bar_neck());
  EXPECT_EQ(radial.paths[0].augmentation_method, cagebench::AugmentationMethod::kRadial);
  EXPECT_EQ(scaled.paths[0].augmentation_method, cagebench::AugmentationMethod::kScaledHull);
  EXPECT_EQ(radial.paths[0].lk, scaled.paths[0].lk);
  EXPECT_EQ(radial.verdict, Verdict::kCaged);
}

TEST(Certificate, ReachBoundIsAboveTheDistanceAtEveryPointOfTheHull) {
  Polyline saddle;  // a non-planar loop: its hull is solid
  for (int i = 0; i < 40; ++i) {
    const double t = 2 * M_PI * i / 40;
    saddle.push_back(Vec3(std::cos(t), std::sin(t), 0.4 * std::cos(2 * t)));
  }
  const cagebench::LoopHull hull(saddle);
  ASSERT_EQ(hull.dimension(), 3);
  const auto gamma = cagebench::tool_segments(cagebench::plain_loop(saddle));
  const cagebench::ReachBound bound = hull.reach_bound(gamma, 1e-3);
  EXPECT_LE(bound.lower, bound.upper);
  EXPECT_LE(bound.upper - bound.lower, 1e-3 + 1e-9);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> weight(0, 1);
  double sampled = 0;
  for (int trial = 0; trial < 2000; ++trial) {  // random points of the hull: convex combinations
    Vec3 p = Vec3::Zero();
    double total = 0;
    for (const Vec3& v : hull.vertices()) {
      const double w = std::pow(weight(rng), 8);
      p += w * v;
      total += w;
    }
    p /= total;
    sampled = std::max(sampled, cagebench::distance_to_segments(p, gamma));
  }
  EXPECT_LE(sampled, bound.upper);
  EXPECT_GT(sampled, 0.5 * bound.upper);
}

TEST(Certificate, ExactHullMembershipOfAFlatLoop) {
  const cagebench::LoopHull hull(circle(Vec3::Zero(), 1, 4));  // the square |x| + |y| <= 1, z = 0
  EXPECT_TRUE(hull.contains(Vec3(0, 0, 0)));
  EXPECT_TRUE(hull.contains(Vec3(0.5, 0.5, 0)));  // on an edge
  EXPECT_FALSE(hull.contains(Vec3(0, 0, 1e-300)));
  EXPECT_FALSE(hull.contains(Vec3(0.5, 0.5000001, 0)));
  EXPECT_TRUE(hull.meets_segment(Vec3(0, 0, -1), Vec3(0, 0, 1)));
  EXPECT_FALSE(hull.meets_segment(Vec3(2, 0, -1), Vec3(2, 0, 1)));
  EXPECT_DOUBLE_EQ(hull.diameter(), 2);
}

// Membership in a flat hull of many corners (found by bisection over the fan at one corner): every
// corner belongs to it; points just inside the inscribed circle belong and points just outside the
// circumscribed one do not, in every direction, the directions of the corners included.
TEST(Certificate, HullMembershipOfAManyCorneredFlatLoopInEveryDirection) {
  const int n = 1000;
  const Polyline polygon = circle(Vec3(0.1, -0.2, 0.3), 1, n);
  const cagebench::LoopHull hull(polygon);
  for (const Vec3& corner : polygon) EXPECT_TRUE(hull.contains(corner));
  const double inradius = std::cos(M_PI / n);
  for (int k = 0; k < 4 * n; ++k) {
    const double angle = 2 * M_PI * k / (4 * n);
    const Vec3 direction(std::cos(angle), std::sin(angle), 0);
    EXPECT_TRUE(hull.contains(Vec3(0.1, -0.2, 0.3) + 0.999 * inradius * direction)) << k;
    EXPECT_FALSE(hull.contains(Vec3(0.1, -0.2, 0.3) + 1.001 * direction)) << k;
  }
  EXPECT_FALSE(hull.contains(Vec3(0.1, -0.2, 0.3 + 1e-9)));
}

// A double fork in the dumbbell: p and p' run from one ball to the other on either side of the
// axis and cross at the bar's centre, where the loop surrounds them.
cagebench::DoubleFork bar_fork() {
  const Dumbbell& d = dumbbell();
  cagebench::DoubleFork f;
  const Vec3 side(0.025, 0, 0);
  f.p = {d.low + side, bar_centre(), d.high + side};
  f.p_prime = {d.low - side, bar_centre(), d.high - side};
  f.d = 0.045;
  return f;
}

TEST(Certificate, DoubleForkIsCagedByTheorem1AndAWideGapFailsProposition2) {
  const cagebench::DoubleFork fork = bar_fork();
  const Certificate c =
      cagebench::verify_fork(queries(), cagebench::plain_loop(circle(bar_centre(), 0.02)), fork);
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 1");
  ASSERT_EQ(c.paths.size(), 2u);
  EXPECT_EQ(std::abs(c.paths[0].lk), 1);
  EXPECT_EQ(std::abs(c.paths[1].lk), 1);
  EXPECT_TRUE(c.paths_meet);
  EXPECT_NEAR(c.d_measured, 0.05 * 0.1 / std::hypot(0.025, 0.1), 1e-9);
  EXPECT_EQ(c.d, 0.045);
  EXPECT_GT(c.epsilon, 0);
  EXPECT_FALSE(c.reach_checked);

  const Certificate wide = cagebench::verify_fork(queries(), two_tools(120), fork);
  EXPECT_GT(wide.gap_reach, wide.epsilon);
  EXPECT_EQ(wide.verdict, Verdict::kUndecided);
  EXPECT_EQ(cagebench::to_string(wide.theorem), "Proposition 2 (gap reach)");
  EXPECT_TRUE(has_reason(wide, "Proposition 2"));

  const Certificate big =
      cagebench::verify_fork(queries(), cagebench::plain_loop(circle(bar_centre(), 0.03)), fork);
  EXPECT_EQ(big.verdict, Verdict::kUndecided);  // diam 0.06 > d; no reach condition for forks
  EXPECT_TRUE(has_reason(big, "diam(S(l))"));
}

// The circle around the bar as two half circles whose second starts 1e-17 m from where the
// first ends: a loop closed up to rounding, as a closed gripper leaves its pads.
Loop rounding_gap_loop() {
  Loop loop = two_tools(0);
  loop.tools[1].back() = loop.tools[0].front();
  loop.tools[1].front() = loop.tools[0].back() + Vec3(1e-17, 0, 0);
  return loop;
}

TEST(Certificate, ALoopClosedUpToRoundingIsNotAugmentedAndNamesTheTheoremAlone) {
  const Loop loop = rounding_gap_loop();
  const double gap = cagebench::longest_gap(loop);
  ASSERT_GT(gap, 0);
  ASSERT_LT(gap, 1e-16);
  EXPECT_LT(gap, cagebench::gap_tolerance(loop));
  EXPECT_FALSE(cagebench::is_augmented(loop));
  const Certificate neck = cagebench::verify_neck(queries(), loop, bar_neck());
  EXPECT_FALSE(neck.augmented);
  EXPECT_EQ(neck.gap, gap);
  EXPECT_LT(neck.gap_reach, neck.epsilon);
  EXPECT_EQ(neck.verdict, Verdict::kCaged) << (neck.reasons.empty() ? "" : neck.reasons.front());
  EXPECT_EQ(cagebench::to_string(neck.theorem), "Theorem 2");
  const Certificate fork = cagebench::verify_fork(queries(), loop, bar_fork());
  EXPECT_FALSE(fork.augmented);
  EXPECT_EQ(fork.verdict, Verdict::kCaged) << (fork.reasons.empty() ? "" : fork.reasons.front());
  EXPECT_EQ(cagebench::to_string(fork.theorem), "Theorem 1");
  // Its JSON form lists no gap segment, yet gives the longest gap.
  const nlohmann::json j = cagebench::to_json(loop);
  EXPECT_TRUE(j["gaps"].empty());
  EXPECT_EQ(j["gap"].get<double>(), gap);
  EXPECT_EQ(cagebench::to_json(two_tools(20))["gaps"].size(), 2u);
}

TEST(Certificate, ALoopClosedUpToRoundingIsStillHeldToTheGapCondition) {
  cagebench::Neck thin = bar_neck();
  thin.epsilon = 1e-20;  // below the rounding gap's reach
  const Certificate c = cagebench::verify_neck(queries(), rounding_gap_loop(), thin);
  EXPECT_FALSE(c.augmented);
  EXPECT_GT(c.gap_reach, c.epsilon);
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_TRUE(has_reason(c, "Corollary 1"));
  EXPECT_EQ(cagebench::to_string(c.theorem), "Theorem 2");
}

TEST(Certificate, ALoopWithAnEmptyToolCurveIsRefusedAsBadInput) {
  Loop loop = two_tools(20);
  loop.tools.insert(loop.tools.begin() + 1, Polyline{});
  EXPECT_THROW(cagebench::verify_neck(queries(), loop, bar_neck()), cagebench::InputError);
  EXPECT_THROW(cagebench::verify_fork(queries(), loop, bar_fork()), cagebench::InputError);
}

TEST(Certificate, JsonHoldsEveryNumber) {
  const Certificate c = cagebench::verify_neck(
      queries(), cagebench::plain_loop(circle(bar_centre(), 0.02)), bar_neck());
  const nlohmann::json j = cagebench::to_json(c);
  for (const char* key : {"verdict", "theorem", "reasons", "lk", "diam_S", "rho", "d", "epsilon",
                          "gap", "gap_reach", "clearance", "ends_outside_S", "paths"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["verdict"], "caged");
}

}  // namespace

namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_certificate";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

int run(const std::string& arguments, const std::string& output) {
  const int status = std::system(
      (std::string(CAGEBENCH_BINARY) + " " + arguments + " > " + output + " 2> " + output + ".err")
          .c_str());
  return WEXITSTATUS(status);
}

TEST(VerifyCommand, PrintsTheCertificateAsJsonAndRefusesBadInput) {
  const std::string mesh = temp_path("dumbbell.off"), loop = temp_path("loop.json");
  const std::string necks = temp_path("necks.json"), out = temp_path("out.json");
  cagebench::write_mesh(mesh, dumbbell().mesh);
  std::ofstream(loop)
      << cagebench::to_json(cagebench::plain_loop(circle(bar_centre(), 0.03))).dump();
  std::ofstream(necks) << nlohmann::json{{"necks", {cagebench::to_json(bar_neck())}}}.dump();
  ASSERT_EQ(run("verify --mesh " + mesh + " --loop " + loop + " --neck " + necks + " --json", out),
            0);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["verdict"], "caged");
  EXPECT_EQ(j["theorem"], "Theorem 2 (reach)");
  EXPECT_EQ(std::abs(j["lk"].get<int>()), 1);
  EXPECT_NEAR(j["rho"].get<double>(), 0.03, 1e-4);
  EXPECT_EQ(run("verify --mesh " + mesh + " --loop " + loop + " --neck " + necks, out), 0);
  EXPECT_EQ(
      run("verify --mesh " + mesh + " --loop " + loop + " --neck " + necks + " --index 3", out), 2);
  EXPECT_EQ(run("verify --mesh " + mesh + " --loop " + mesh + " --neck " + necks, out), 2);
  EXPECT_EQ(run("verify --mesh " + mesh + " --loop " + loop, out), 2);
}

}  // namespace
