// The escape planner: its collision kernel against analytic distances, the near-cage whose gap
// lets the bar through (found) and the same loop closed (holds), the rigid core, determinism by
// seed, and refusals of bad input (library and command line).

#include "cagebench/base/error.hpp"
#include "cagebench/certificate/surface_loops.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/plan/escape_planner.hpp"
#include "cagebench/plan/wires.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace cagebench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBarRadius = 0.008;
constexpr double kBallRadius = 0.05;

const SurfaceMesh& dumbbell() {
  static const SurfaceMesh mesh =
      make_procedural("dumbbell", {{"R", kBallRadius}, {"r", kBarRadius}, {"L", 0.1}}).mesh;
  return mesh;
}

double bar_middle() {
  double low = 1e9, high = -1e9;
  for (const Vec3& v : dumbbell().vertices) {
    low = std::min(low, v.z());
    high = std::max(high, v.z());
  }
  return 0.5 * (low + high);
}

// A circle of `radius` about the bar's axis at its middle, leaving out an arc whose chord is
// `gap` (0: closed): one tool curve, so its gap is open space.
Loop ring_around_bar(double radius, double gap) {
  const double missing = gap > 0 ? 2 * std::asin(gap / (2 * radius)) : 0;
  const int n = 96;
  Polyline points;
  for (int i = 0; i <= n; ++i) {
    const double a = missing / 2 + (2 * kPi - missing) * i / n;
    points.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), bar_middle()));
  }
  return Loop{{points}};
}

PlanTools wires_of(const Loop& loop, double wire_radius = 0.0015) {
  PlanTools tools;
  tools.wires = wire_tools(loop, dumbbell(), wire_radius).wires;
  return tools;
}

PlanBody surface_body() {
  PlanBody body;
  body.surface = dumbbell();
  return body;
}

PlanOptions quick(int runs, double seconds) {
  PlanOptions options;
  options.runs = runs;
  options.time_limit = seconds;
  return options;
}

TEST(CollisionWorld, OverlapAndClearanceMatchTheBallAnalytically) {
  // A box beside the dumbbell's lower ball (centre (0, 0, R)), 4 mm from it.
  const PlanBody body = surface_body();
  PlanTools tools;
  OrientedBox box;
  box.half_extents = Vec3(0.01, 0.02, 0.02);
  box.center = Vec3(kBallRadius + 0.01 + 0.004, 0, kBallRadius);
  tools.boxes.push_back(box);
  const CollisionWorld world(body, tools);
  EXPECT_FALSE(world.start_problem().has_value());
  EXPECT_NEAR(world.clearance(Motion::Identity()), 0.004, 2e-4);
  Motion towards = Motion::Identity();
  towards.translation() = Vec3(0.003, 0, 0);
  EXPECT_FALSE(world.collides(towards));
  EXPECT_NEAR(world.clearance(towards), 0.001, 2e-4);
  towards.translation() = Vec3(0.005, 0, 0);
  EXPECT_TRUE(world.collides(towards));
  EXPECT_EQ(world.clearance(towards), 0);
  EXPECT_NEAR(world.thinnest_tool(), 0.02, 1e-12);
}

TEST(EscapePlanner, FindsTheWayOutThroughAGapWiderThanTheBar) {
  // Gap 26 mm, bar 16 mm thick, wire 1.5 mm: the bar slips out sideways.
  const PlanReport report =
      plan_escapes(surface_body(), wires_of(ring_around_bar(0.02, 0.026)), quick(4, 10));
  EXPECT_EQ(report.escapes, 4);
  for (const PlanRun& run : report.runs) {
    ASSERT_EQ(run.outcome, PlanOutcome::kEscaped);
    ASSERT_GE(run.path.size(), 2u);
    EXPECT_TRUE(run.path.front().isApprox(Motion::Identity(), 1e-12));
    // The end pose puts the object's bounding sphere clear of the tools' bounding sphere.
    const Vec3 end = run.path.back() * report.object_sphere.center;
    EXPECT_GT((end - report.tools_sphere.center).norm(),
              report.object_sphere.radius + report.tools_sphere.radius);
    EXPECT_GT(run.min_clearance, 0);
    EXPECT_GT(run.path_length, 0.1);
  }
}

TEST(EscapePlanner, FindsNoWayOutOfTheSameLoopClosed) {
  const PlanReport report =
      plan_escapes(surface_body(), wires_of(ring_around_bar(0.02, 0)), quick(2, 3));
  EXPECT_EQ(report.escapes, 0);
  EXPECT_EQ(report.failed, 0);
  for (const PlanRun& run : report.runs) {
    EXPECT_EQ(run.outcome, PlanOutcome::kNoEscape);
    EXPECT_GT(run.states_checked, 1000u);
  }
}

TEST(EscapePlanner, TheRigidCoreEscapesTheGapAndNotTheClosedLoop) {
  // The neck's core: the bar's tube (epsilon = bar radius) between its end balls (d = R).
  const double z = bar_middle();
  const KeptFeature neck{
      {Vec3(0, 0, z - 0.1), Vec3(0, 0, z + 0.1)}, kBarRadius * 0.98, kBallRadius * 0.98};
  const PlanBody core = core_body({neck});
  EXPECT_EQ(core.capsules.size(), 1u);
  EXPECT_EQ(core.balls.size(), 2u);
  EXPECT_EQ(plan_escapes(core, wires_of(ring_around_bar(0.02, 0.026)), quick(2, 10)).escapes, 2);
  EXPECT_EQ(plan_escapes(core, wires_of(ring_around_bar(0.02, 0)), quick(2, 2)).escapes, 0);
}

TEST(EscapePlanner, TheSameSeedGivesTheSamePathBitForBit) {
  const PlanTools tools = wires_of(ring_around_bar(0.02, 0.03));
  const PlanReport first = plan_escapes(surface_body(), tools, quick(2, 10));
  const PlanReport second = plan_escapes(surface_body(), tools, quick(2, 10));
  const PlanReport alone = plan_escapes(surface_body(), tools, quick(1, 10));
  ASSERT_EQ(first.escapes, 2);
  ASSERT_EQ(second.escapes, 2);
  ASSERT_EQ(alone.escapes, 1);
  for (std::size_t r = 0; r < 2; ++r) {
    ASSERT_EQ(first.runs[r].path.size(), second.runs[r].path.size());
    EXPECT_EQ(first.runs[r].states_checked, second.runs[r].states_checked);
    for (std::size_t k = 0; k < first.runs[r].path.size(); ++k)
      EXPECT_TRUE(first.runs[r].path[k].matrix() == second.runs[r].path[k].matrix());
  }
  // Run 0 alone is run 0 among others.
  ASSERT_EQ(alone.runs[0].path.size(), first.runs[0].path.size());
  for (std::size_t k = 0; k < alone.runs[0].path.size(); ++k)
    EXPECT_TRUE(alone.runs[0].path[k].matrix() == first.runs[0].path[k].matrix());
  // Another seed takes another path.
  PlanOptions other = quick(1, 10);
  other.seed = 2;
  const PlanReport elsewhere = plan_escapes(surface_body(), tools, other);
  ASSERT_EQ(elsewhere.escapes, 1);
  EXPECT_NE(elsewhere.runs[0].seed, first.runs[0].seed);
}

TEST(EscapePlanner, AStatesBudgetStopsEveryRunAtTheSamePlace) {
  PlanOptions options = quick(2, 60);
  options.max_states = 20000;
  const PlanTools closed = wires_of(ring_around_bar(0.02, 0));
  const PlanReport first = plan_escapes(surface_body(), closed, options);
  const PlanReport second = plan_escapes(surface_body(), closed, options);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(first.runs[r].outcome, PlanOutcome::kNoEscape);
    EXPECT_LT(first.runs[r].seconds, 30);  // stopped by the budget, not the clock
    EXPECT_GE(first.runs[r].states_checked, options.max_states);
    EXPECT_LT(first.runs[r].states_checked, 2 * options.max_states);
    EXPECT_EQ(first.runs[r].states_checked, second.runs[r].states_checked);
  }
}

TEST(EscapePlanner, EveryPlannerFindsTheWideGap) {
  for (const std::string& name : planner_names()) {
    PlanOptions options = quick(1, 20);
    options.planner = planner_kind_from_string(name);
    const PlanReport report =
        plan_escapes(surface_body(), wires_of(ring_around_bar(0.02, 0.03)), options);
    EXPECT_EQ(report.escapes, 1) << name;
  }
  EXPECT_THROW(planner_kind_from_string("astar"), InputError);
}

TEST(EscapePlanner, RefusesBadInput) {
  PlanTools through_the_bar;
  OrientedBox box;
  box.center = Vec3(0, 0, bar_middle());
  box.half_extents = Vec3(0.03, 0.002, 0.002);
  through_the_bar.boxes.push_back(box);
  try {
    plan_escapes(surface_body(), through_the_bar, quick(1, 1));
    ADD_FAILURE() << "a start in collision was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start pose is in collision"), std::string::npos);
  }
  const PlanTools tools = wires_of(ring_around_bar(0.02, 0));
  EXPECT_THROW(plan_escapes(surface_body(), tools, quick(1, 0)), InputError);
  EXPECT_THROW(plan_escapes(surface_body(), tools, quick(0, 1)), InputError);
  EXPECT_THROW(plan_escapes(surface_body(), tools, quick(1, std::nan(""))), InputError);
  EXPECT_THROW(plan_escapes(surface_body(), PlanTools{}, quick(1, 1)), InputError);
  EXPECT_THROW(plan_escapes(PlanBody{}, tools, quick(1, 1)), InputError);
}

TEST(WireTools, ALoopOnTheSurfaceIsMovedOutToStartClear) {
  const Loop on_bar = ring_around_bar(kBarRadius, 0);
  const WireTools wires = wire_tools(on_bar, dumbbell(), 0.001);
  EXPECT_NEAR(wires.largest_offset, 0.002, 3e-4);
  PlanTools tools;
  tools.wires = wires.wires;
  const CollisionWorld world(surface_body(), tools);
  EXPECT_FALSE(world.start_problem().has_value());
  EXPECT_GT(world.clearance(Motion::Identity()), 0.0005);
  // A loop through the solid is refused.
  EXPECT_THROW(wire_tools(ring_around_bar(kBarRadius / 2, 0), dumbbell(), 0.001), InputError);
}

// Two 10 cm cubes 2.5 mm apart, as one object.
SurfaceMesh two_cubes(double gap) {
  SurfaceMesh mesh;
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const double x0 : {0.0, 0.1 + gap}) {
    const int first = static_cast<int>(mesh.vertices.size());
    for (int k = 0; k < 8; ++k)
      mesh.vertices.emplace_back(x0 + 0.1 * (k & 1), 0.1 * ((k >> 1) & 1), 0.1 * ((k >> 2) & 1));
    for (const auto& f : faces) mesh.faces.push_back({first + f[0], first + f[1], first + f[2]});
  }
  return mesh;
}

// A loop around the first cube runs through the gap, too narrow for the default wire (the
// diagonal / 200 = 1.2 mm, placed 2.4 mm out): the wire is made thinner until it fits, and
// every point of it lies outside both cubes; a radius asked for is not thinned.
TEST(WireTools, AWireThatDoesNotFitAGapIsMadeThinner) {
  const double gap = 0.0025;
  const SurfaceMesh cubes = two_cubes(gap);
  Polyline square;
  const Vec3 corners[5] = {
      {0, 0, 0.05}, {0.1, 0, 0.05}, {0.1, 0.1, 0.05}, {0, 0.1, 0.05}, {0, 0, 0.05}};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 20; ++k)
      square.push_back(corners[side] + (corners[side + 1] - corners[side]) * (k / 20.0));
  square.push_back(square.front());
  const Loop loop{{square}};
  const double diagonal = std::sqrt(std::pow(0.2 + gap, 2) + 2 * 0.01);
  const WireTools wires = wire_tools(loop, cubes);
  EXPECT_LT(wires.radius, diagonal / 200 * 0.75);
  EXPECT_GE(wires.radius, diagonal / 200 / 8 * 0.99);
  PlanBody body;
  body.surface = cubes;
  PlanTools tools;
  tools.wires = wires.wires;
  EXPECT_FALSE(CollisionWorld(body, tools).start_problem().has_value());
  const SurfaceQueries surface(cubes);
  for (const Capsule& c : wires.wires) {
    EXPECT_FALSE(surface.contains(c.a));
    EXPECT_GT(surface.segment_distance(c.a, c.b), wires.radius);
  }
  EXPECT_THROW(wire_tools(loop, cubes, diagonal / 200), InputError);
}

TEST(WireTools, AnOpenedLoopLeavesOutHalfAndLetsTheBarOut) {
  const Loop closed = ring_around_bar(0.02, 0);
  const Loop opened = opened_loop(closed);
  ASSERT_EQ(opened.tools.size(), 1u);
  EXPECT_NEAR(
      closed_length(opened.tools[0]) - (opened.tools[0].back() - opened.tools[0].front()).norm(),
      0.5 * 2 * kPi * 0.02, 2 * kPi * 0.02 / 96 + 1e-4);
  // The half left out is a gap of 40 mm, wider than the 16 mm bar.
  EXPECT_EQ(plan_escapes(surface_body(), wires_of(opened), quick(2, 10)).escapes, 2);
}

using testing::run_cagebench;
using testing::shell_quote;

TEST(PlanCli, TheDumbbellCageHoldsAndItsOpenedControlEscapes) {
  const auto r = run_cagebench(
      "plan " + shell_quote(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json") +
          " --runs 2 --time 2 --json --quiet",
      300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["configuration"], "certified cage");
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_EQ(j["caged"]["runs"], 2);
  EXPECT_EQ(j["opened"]["escapes"], 2);
  EXPECT_LT(j["opened"]["median_escape_s"].get<double>(), 1.0);
}

TEST(PlanCli, BadInputExitsTwoWithOneLine) {
  const std::string dir = testing::fresh_temp_dir("plan_cli");
  const std::string mesh = dir + "/dumbbell.off";
  ASSERT_EQ(run_cagebench("object dumbbell --out " + shell_quote(mesh)).exit_code, 0);
  const std::string no_tools = dir + "/none.json";
  std::ofstream(no_tools) << R"({"boxes": []})";
  const std::string colliding = dir + "/through.json";
  std::ofstream(colliding)
      << R"({"boxes": [{"center": [0, 0, 0.15], "half_extents": [0.03, 0.002, 0.002]}]})";
  for (const std::string& args :
       {"plan " + shell_quote(mesh) + " --boxes " + shell_quote(no_tools),
        "plan " + shell_quote(mesh) + " --boxes " + shell_quote(colliding),
        "plan " + shell_quote(mesh) + " --boxes " + shell_quote(colliding) + " --time 0",
        "plan " + shell_quote(mesh) + " --boxes " + shell_quote(colliding) + " --planner astar",
        "plan " + shell_quote(mesh)}) {
    const auto r = run_cagebench(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  const auto r = run_cagebench("plan " + shell_quote(mesh) + " --boxes " + shell_quote(colliding));
  EXPECT_NE(r.err.find("start pose is in collision"), std::string::npos) << r.err;
  // An option's range is written short (not the largest double in 309 digits).
  const auto step = run_cagebench("plan " + shell_quote(mesh) + " --boxes " +
                                  shell_quote(colliding) + " --step -1");
  EXPECT_EQ(step.exit_code, 2);
  EXPECT_LT(step.err.size(), 120u) << step.err;
  EXPECT_NE(step.err.find("--step: expected a number in [0, 1e6], got -1"), std::string::npos)
      << step.err;
}

}  // namespace
}  // namespace cagebench
