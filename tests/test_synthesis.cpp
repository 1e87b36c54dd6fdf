// Cage synthesis by approach-and-close: the cageable edges of Algorithm 5, region-based and
// loop-based synthesis around the neck of a spool with one and two hands, attempts on refusal,
// and bit-for-bit determinism. A geometric stand-in verifies the loops: it accepts a loop that
// winds once around the neck's axis with every gap narrower than the neck.

#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace {

using cagebench::GripperModel;
using cagebench::SurfaceMesh;
using cagebench::Vec3;

const GripperModel& pr2() {
  static const GripperModel model =
      cagebench::load_gripper(std::string(CAGEBENCH_SOURCE_DIR) + "/robots/pr2_gripper.json");
  return model;
}

// A closed surface of revolution about the z axis from a profile of (radius, z) points running
// from the bottom pole to the top pole (first and last radius 0).
SurfaceMesh revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
  SurfaceMesh m;
  m.vertices.emplace_back(0, 0, profile.front().second);
  const int rings = static_cast<int>(profile.size()) - 2;
  for (int k = 1; k <= rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * M_PI * j / segments;
      m.vertices.emplace_back(profile[k].first * std::cos(a), profile[k].first * std::sin(a),
                              profile[k].second);
    }
  const int top = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, profile.back().second);
  auto at = [&](int ring, int j) { return 1 + ring * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({0, at(0, j + 1), at(0, j)});
    m.faces.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
    for (int k = 0; k + 1 < rings; ++k) {
      m.faces.push_back({at(k, j), at(k, j + 1), at(k + 1, j + 1)});
      m.faces.push_back({at(k, j), at(k + 1, j + 1), at(k + 1, j)});
    }
  }
  return m;
}

// A spool: discs of radius `wide` at both ends of a neck of radius `neck` (|z| < 0.06).
SurfaceMesh spool(double neck, double wide) {
  return revolve({{0, -0.1},
                  {wide, -0.1},
                  {wide, -0.06},
                  {neck, -0.06},
                  {neck, 0.06},
                  {wide, 0.06},
                  {wide, 0.1},
                  {0, 0.1}},
                 64);
}

// The stand-in certificate: the closed loop winds once around the z axis and no gap is as wide
// as `max_gap` (the neck's diameter for one hand).
cagebench::LoopVerifier winds_around_neck(double max_gap) {
  return [max_gap](const cagebench::Loop& loop) {
    cagebench::Polyline closed;
    for (std::size_t t = 0; t < loop.tools.size(); ++t) {
      closed.insert(closed.end(), loop.tools[t].begin(), loop.tools[t].end());
      const Vec3& next = loop.tools[(t + 1) % loop.tools.size()].front();
      if ((next - loop.tools[t].back()).norm() >= max_gap) return false;
    }
    double winding = 0;
    for (std::size_t k = 0; k < closed.size(); ++k) {
      const Vec3& a = closed[k];
      const Vec3& b = closed[(k + 1) % closed.size()];
      winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
    }
    return std::abs(std::abs(winding) - 2 * M_PI) < 1e-6;
  };
}

const cagebench::Polyline kNeckPath = {Vec3(0, 0, -0.05), Vec3(0, 0, 0), Vec3(0, 0, 0.05)};

TEST(Synthesis, CageableEdgesOfNecksAndForks) {
  EXPECT_EQ(cagebench::cageable_edges(kNeckPath, {}).size(), 2u);
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0), d(3, 0, 0), x(1, 1, 0), y(2, 1, 0);
  const auto edges = cagebench::cageable_edges({a, b, c, d}, {x, b, c, y});
  // The shared edge (b, c) and the four edges leaving it.
  ASSERT_EQ(edges.size(), 5u);
  EXPECT_EQ(edges[0].first, b);
  EXPECT_EQ(edges[0].second, c);
}

TEST(Synthesis, RegionBasedCagesASpoolNeckWithOneHand) {
  const double neck = 0.015;
  cagebench::GripperWorld world(spool(neck, 0.08), pr2());
  cagebench::SynthesisOptions options;
  options.seed = 7;
  const cagebench::SynthesisResult r =
      cagebench::region_based_synthesis(world, kNeckPath, {}, winds_around_neck(2 * neck), options);
  ASSERT_TRUE(r.caged);
  ASSERT_EQ(r.poses.size(), 1u);
  ASSERT_FALSE(r.attempts.empty());
  EXPECT_EQ(r.attempts.back().outcome, cagebench::AttemptOutcome::kCaged);
  EXPECT_LE(cagebench::penetration_depth(world, r.poses[0]), 1e-3);
  EXPECT_FALSE(cagebench::in_collision(world, r.poses[0]));
  // The approach direction is orthogonal to the edge (z), the fingers close along e x V1.
  const Eigen::Matrix3d frame = r.poses[0].palm.linear();
  EXPECT_NEAR(frame.col(0).z(), 0, 1e-12);
  EXPECT_NEAR(std::abs(frame.col(2).z()), 1, 1e-12);
  EXPECT_TRUE(winds_around_neck(2 * neck)(r.loop));
  EXPECT_TRUE(winds_around_neck(2 * neck)(cagebench::caging_loop(pr2(), r.poses[0])));
}

TEST(Synthesis, ResultJsonListsPosesLoopAndAttempts) {
  cagebench::GripperWorld world(spool(0.015, 0.08), pr2());
  const cagebench::SynthesisResult r = cagebench::region_based_synthesis(
      world, kNeckPath, {}, winds_around_neck(0.03), cagebench::SynthesisOptions{});
  ASSERT_TRUE(r.caged);
  const nlohmann::json j = cagebench::to_json(pr2(), r);
  EXPECT_TRUE(j["caged"].get<bool>());
  EXPECT_EQ(j["poses"].size(), 1u);
  EXPECT_EQ(j["loop"]["tools"].size(), 1u);
  ASSERT_EQ(j["attempts"].size(), r.attempts.size());
  EXPECT_EQ(j["attempts"].back()["outcome"], "caged");
  EXPECT_EQ(cagebench::pose_from_json(j["poses"][0], "pose").phi, r.poses[0].phi);
}

TEST(Synthesis, RefusedLoopsUseAllTriesPerEdge) {
  cagebench::GripperWorld world(spool(0.015, 0.08), pr2());
  cagebench::SynthesisOptions options;
  options.tries_per_edge = 6;
  const cagebench::SynthesisResult r = cagebench::region_based_synthesis(
      world, kNeckPath, {}, [](const cagebench::Loop&) { return false; }, options);
  EXPECT_FALSE(r.caged);
  ASSERT_EQ(r.attempts.size(), 12u);  // 2 edges x 6 tries
  EXPECT_EQ(r.attempts[5].site, 0u);
  EXPECT_EQ(r.attempts[6].site, 1u);
  for (const cagebench::Attempt& a : r.attempts) {
    EXPECT_EQ(a.outcome, cagebench::AttemptOutcome::kNotVerified)
        << cagebench::to_string(a.outcome);
    EXPECT_NEAR(a.v1[0].dot(Vec3::UnitZ()), 0, 1e-12);
  }
}

// A stop condition that turns true after its 5th question ends the search there: the attempts
// made before it are kept, and the result says it was stopped; without one, all 12 are made.
TEST(Synthesis, StopConditionEndsTheSearchBetweenAttempts) {
  cagebench::GripperWorld world(spool(0.015, 0.08), pr2());
  cagebench::SynthesisOptions options;
  options.tries_per_edge = 6;
  int asked = 0;
  options.stop = [&asked] { return ++asked > 5; };
  const auto refuse = [](const cagebench::Loop&) { return false; };
  const cagebench::SynthesisResult r =
      cagebench::region_based_synthesis(world, kNeckPath, {}, refuse, options);
  EXPECT_FALSE(r.caged);
  EXPECT_TRUE(r.stopped());
  EXPECT_EQ(r.attempts.size(), 5u);
  EXPECT_EQ(asked, 6);  // asked once more after the search was stopped: never again
  asked = 0;
  cagebench::Polyline ring;
  for (int k = 0; k < 12; ++k)
    ring.emplace_back(0.015 * std::cos(2 * M_PI * k / 12), 0.015 * std::sin(2 * M_PI * k / 12),
                      0.01);
  const cagebench::SynthesisResult l =
      cagebench::loop_based_synthesis(world, ring, refuse, options);
  EXPECT_TRUE(l.stopped());
  EXPECT_EQ(l.attempts.size(), 5u);
  options.stop = nullptr;
  const cagebench::SynthesisResult all =
      cagebench::region_based_synthesis(world, kNeckPath, {}, refuse, options);
  EXPECT_FALSE(all.stopped());
  EXPECT_EQ(all.attempts.size(), 12u);
}

// An attempt budget ends the search after exactly that many attempts, says so, and leaves the
// stop condition unasked from then on.
TEST(Synthesis, AttemptBudgetEndsTheSearchAfterThatManyAttempts) {
  cagebench::GripperWorld world(spool(0.015, 0.08), pr2());
  cagebench::SynthesisOptions options;
  options.tries_per_edge = 6;
  options.max_attempts = 7;
  int asked = 0;
  options.stop = [&asked] { return ++asked > 100; };
  const auto refuse = [](const cagebench::Loop&) { return false; };
  const cagebench::SynthesisResult r =
      cagebench::region_based_synthesis(world, kNeckPath, {}, refuse, options);
  EXPECT_EQ(r.stop, cagebench::SearchStop::kAttemptBudget);
  EXPECT_EQ(r.attempts.size(), 7u);
  EXPECT_EQ(asked, 7);  // before each of the 7 attempts, not after the budget was spent
  options.stop = [] { return true; };
  options.max_attempts = 0;
  EXPECT_EQ(cagebench::region_based_synthesis(world, kNeckPath, {}, refuse, options).stop,
            cagebench::SearchStop::kStopCondition);
}

TEST(Synthesis, TwoHandsApproachInOpposition) {
  const double neck = 0.06;
  cagebench::GripperWorld world(spool(neck, 0.15), pr2());
  cagebench::SynthesisOptions options;
  options.hands = 2;
  options.seed = 3;
  // The fingertips rest on the thick neck; the two gaps between the hands are augmentation
  // segments, so the stand-in only asks that the loop through both hands winds around the neck.
  const cagebench::SynthesisResult r = cagebench::region_based_synthesis(
      world, kNeckPath, {}, winds_around_neck(std::numeric_limits<double>::infinity()), options);
  ASSERT_TRUE(r.caged);
  ASSERT_EQ(r.poses.size(), 2u);
  ASSERT_EQ(r.loop.tools.size(), 2u);
  const Vec3 d0 = r.poses[0].palm.linear().col(0), d1 = r.poses[1].palm.linear().col(0);
  EXPECT_GE(std::acos(std::clamp(d0.dot(d1), -1.0, 1.0)), 0.75 * M_PI - 1e-9);
  EXPECT_FALSE(cagebench::grippers_overlap(pr2(), r.poses[0], r.poses[1]));
  for (const auto& pose : r.poses) EXPECT_LE(cagebench::penetration_depth(world, pose), 1e-3);
}

TEST(Synthesis, LoopBasedFitsTheGripperToAnApproximateLoop) {
  const double neck = 0.015;
  cagebench::GripperWorld world(spool(neck, 0.08), pr2());
  cagebench::Polyline ring;
  for (int k = 0; k < 12; ++k)
    ring.emplace_back(neck * std::cos(2 * M_PI * k / 12), neck * std::sin(2 * M_PI * k / 12), 0.01);
  const cagebench::SynthesisResult r = cagebench::loop_based_synthesis(
      world, ring, winds_around_neck(2 * neck), cagebench::SynthesisOptions{});
  ASSERT_TRUE(r.caged);
  // V1 at vertex 0 points from the vertex to the ring's centre: the palm's x is -x.
  EXPECT_LT((r.poses[0].palm.linear().col(0) - Vec3(-1, 0, 0)).norm(), 1e-9);
  EXPECT_LE(cagebench::penetration_depth(world, r.poses[0]), 1e-3);
}

TEST(Synthesis, SameSeedSameConfigurationBitForBit) {
  auto run = [](std::uint64_t seed) {
    cagebench::GripperWorld world(spool(0.015, 0.08), pr2());
    cagebench::SynthesisOptions options;
    options.seed = seed;
    return cagebench::region_based_synthesis(world, kNeckPath, {}, winds_around_neck(0.03),
                                             options);
  };
  const cagebench::SynthesisResult a = run(11), b = run(11);
  ASSERT_TRUE(a.caged);
  ASSERT_EQ(a.attempts.size(), b.attempts.size());
  EXPECT_EQ(a.poses[0].phi, b.poses[0].phi);
  EXPECT_TRUE((a.poses[0].palm.matrix().array() == b.poses[0].palm.matrix().array()).all());
  for (std::size_t i = 0; i < a.loop.tools[0].size(); ++i)
    EXPECT_TRUE((a.loop.tools[0][i].array() == b.loop.tools[0][i].array()).all());
}

}  // namespace
