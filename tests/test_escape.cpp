// Escape trials of a dumbbell (R = 0.05, r = 0.015, L = 0.1) in a ring of eight static boxes
// around its bar. Ring inner radius 0.025 (between r and R): a cage, rigid and deformable with the
// neck's wide parts kept; inner radius 0.06 (> R): an opened gripper the object falls out of.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/sim/escape.hpp"
#include "cagebench/tests/cli_runner.hpp"
#include "cagebench/tests/escape_fixture.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

using namespace cagebench;

namespace {

constexpr double kPi = 3.14159265358979323846;
const fixture::Dumbbell kDumbbell;
constexpr double kCagingRadius = 0.025;
constexpr double kOpenRadius = 0.06;

double dumbbell_volume(const fixture::Dumbbell& d) {
  return 2 * 4.0 / 3.0 * kPi * std::pow(d.R, 3) + kPi * d.r * d.r * d.L;
}

EscapeOptions rigid_options() {
  EscapeOptions o;
  o.trials = 6;
  o.seed = 7;
  o.sim_time = 1.5;
  return o;
}

EscapeOptions soft_options() {
  EscapeOptions o;
  o.trials = 3;
  o.seed = 11;
  o.sim_time = 1.0;
  o.deformable = true;
  o.solver_iterations = 10;
  o.stiffness = 0.5;
  return o;
}

void expect_same(const TrialResult& a, const TrialResult& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.escaped, b.escaped);
  EXPECT_EQ(a.unstable, b.unstable);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.max_distance, b.max_distance);  // bit for bit
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.max_strain, b.max_strain);
  EXPECT_EQ(a.min_wide_part, b.min_wide_part);
  EXPECT_EQ(a.kept_feature, b.kept_feature);
  EXPECT_EQ(a.final_position, b.final_position);
}

}  // namespace

TEST(EscapeGeometry, GridTetMeshIsAClosedSolidOfTheDumbbellsVolume) {
  const TetMesh tets = fixture::dumbbell_tets(kDumbbell, 0.01);
  const SurfaceMesh surface = boundary_surface(tets);
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : surface.faces)
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  for (const auto& entry : directed) {  // closed and consistently oriented
    const std::pair<int, int> reverse(entry.first.second, entry.first.first);
    EXPECT_EQ(directed.count(reverse) ? directed.at(reverse) : 0, entry.second);
  }
  double volume = 0;
  for (const auto& f : surface.faces)
    volume += surface.vertices[f[0]].dot(surface.vertices[f[1]].cross(surface.vertices[f[2]])) / 6;
  EXPECT_NEAR(volume, dumbbell_volume(kDumbbell), 0.08 * dumbbell_volume(kDumbbell));
}

TEST(EscapeGeometry, StrainAndLoopDistance) {
  TetMesh tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, {{0, 1, 2, 3}}, {}, {}};
  std::vector<Vec3> stretched = tet.vertices;
  for (Vec3& v : stretched) v *= 1.1;
  EXPECT_NEAR(max_edge_strain(tet, stretched), 0.1, 1e-12);
  const Loop circle = fixture::circle_loop(0.5, 64);
  EXPECT_NEAR(distance_to_loop(Vec3(0, 0, 1.2), circle), std::hypot(0.5 * std::cos(kPi / 64), 1.2),
              1e-9);
  EXPECT_NEAR(distance_to_loop(Vec3(0, 0, 0), circle), 0.5 * std::cos(kPi / 64), 1e-9);
}

TEST(EscapeInput, RejectsBadOptionsAndMissingTets) {
  EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.02, kCagingRadius);
  EscapeOptions o;
  o.dt = 1.0 / 240;
  EXPECT_THROW(run_escape_trials(setup, o), InputError);
  o = EscapeOptions{};
  o.density = 0;
  EXPECT_THROW(run_escape_trials(setup, o), InputError);
  // A tool through the bar starts inside the object: reported.
  EscapeSetup overlapping = setup;
  overlapping.obstacles.push_back(
      {Vec3::Zero(), Eigen::Matrix3d::Identity(), Vec3(0.03, 0.005, 0.005)});
  EscapeOptions quick;
  quick.trials = 1;
  quick.sim_time = 0.01;
  EXPECT_GT(run_escape_trials(overlapping, quick).initial_overlap, 0);
  setup.tets.tets.clear();
  EXPECT_THROW(run_escape_trials(setup, EscapeOptions{}), InputError);
}

TEST(EscapeRigid, CagedDumbbellNeverEscapesAndReplaysBitForBit) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.01, kCagingRadius);
  const EscapeReport report = run_escape_trials(setup, rigid_options());
  EXPECT_NEAR(report.mass, 500 * dumbbell_volume(kDumbbell),
              0.08 * 500 * dumbbell_volume(kDumbbell));
  EXPECT_EQ(report.trials, 6);
  EXPECT_EQ(report.initial_overlap, 0);
  EXPECT_EQ(report.unstable, 0);
  EXPECT_EQ(report.escapes, 0);
  EXPECT_LT(report.max_distance, 0.1);  // the ring stays on the bar
  for (const auto& r : report.results) EXPECT_NEAR(r.sim_time, 1.5, 1e-9);
  // Same seed, same result: the whole run again (in parallel, each trial reported as a stage,
  // begun and ended once), and one trial replayed alone.
  std::vector<std::atomic<int>> begun(report.trials), ended(report.trials);
  const EscapeReport again = run_escape_trials(
      setup, rigid_options(), [&](Stage stage, StageEvent event, std::size_t index) {
        EXPECT_EQ(stage, Stage::kEscapeTrial);
        ASSERT_LT(index, begun.size());
        ++(event == StageEvent::kBegin ? begun : ended)[index];
      });
  for (int i = 0; i < report.trials; ++i) {
    expect_same(report.results[i], again.results[i]);
    EXPECT_EQ(begun[i], 1);
    EXPECT_EQ(ended[i], 1);
  }
  expect_same(report.results[3], run_escape_trial(setup, rigid_options(), report.results[3].seed));
  EXPECT_EQ(report.results[3].seed, trial_seed(7, 3));
  EXPECT_NE(trial_seed(7, 3), trial_seed(8, 3));
}

TEST(EscapeRigid, TheBenchTimesEachTrialAndReportsItsOwnTimes) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.01, kCagingRadius);
  EscapeOptions options = rigid_options();
  options.trials = 3;
  const TimedEscapeReport run = run_timed_escape_trials(setup, options);
  ASSERT_EQ(run.trial_ms.size(), 3u);
  for (double ms : run.trial_ms) EXPECT_GT(ms, 0);
  const nlohmann::json j = to_json(run);
  EXPECT_DOUBLE_EQ(j.at("wall_ms").get<double>(), run.wall_ms());
  EXPECT_DOUBLE_EQ(j.at("trial_ms").get<double>(), run.wall_ms() / 3);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(j.at("results").at(i).at("wall_ms").get<double>(), run.trial_ms[i]);
  EXPECT_NEAR(run.sim_to_wall(), 1000 * run.report.sim_time / run.wall_ms(), 1e-12);
}

TEST(EscapeRigid, OpenedRingLetsTheDumbbellEscapeInMostTrials) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.01, kOpenRadius);
  const EscapeReport report = run_escape_trials(setup, rigid_options());
  EXPECT_EQ(report.unstable, 0);
  EXPECT_GE(report.escapes, 4);
  EXPECT_EQ(report.escape_seeds.size(), std::size_t(report.escapes));
  for (const auto& r : report.results) {
    if (r.escaped) {
      EXPECT_GT(r.max_distance, report.threshold);
    }
  }
}

TEST(EscapeDeformable, KeptFeatureCagesWhileTheObjectReallyDeforms) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.0125, kCagingRadius);
  const EscapeReport report = run_escape_trials(setup, soft_options());
  EXPECT_EQ(report.unstable, 0);
  EXPECT_EQ(report.escapes, 0);
  EXPECT_EQ(report.deformed_trials, report.trials);  // every trial reached 10% strain
  for (const auto& r : report.results) {
    EXPECT_GE(r.max_strain, 0.10);
    EXPECT_TRUE(r.kept_feature);
    EXPECT_GE(r.min_wide_part, 0.8 * 0.035);
  }
  expect_same(report.results[0], run_escape_trial(setup, soft_options(), report.results[0].seed));
}

TEST(EscapeDeformable, StiffnessIsConvertedToCloseTheSameStretchPerStep) {
  EXPECT_NEAR(stiffness_for_iterations(0.05, kStiffnessReferenceIterations), 0.05, 1e-15);
  EXPECT_NEAR(stiffness_for_iterations(0.05, 10), 1 - 0.95 * 0.95 * 0.95, 1e-15);
  EXPECT_EQ(stiffness_for_iterations(1.0, 10), 1.0);
  for (int n : {1, 5, 10, 60}) {
    const double k = stiffness_for_iterations(0.2, n);
    EXPECT_GT(k, 0);
    EXPECT_LE(k, 1);
    EXPECT_NEAR(std::pow(1 - k, n), std::pow(0.8, kStiffnessReferenceIterations), 1e-12) << n;
  }
}

TEST(EscapeDeformable, BendingLinksJoinTheFarCornersOfBoundaryTrianglesSharingAnEdge) {
  // Two tets on the triangle 0 1 2, apexes 3 and 4: nine tet edges; the boundary's three edges of
  // the shared triangle each join a face with apex 3 to one with apex 4, so the one bending link
  // is 3-4 (every other pair of far corners is a tet edge already).
  EscapeSetup setup;
  setup.tets.vertices = {Vec3(0, 0, 0), Vec3(0.02, 0, 0), Vec3(0, 0.02, 0),
                         Vec3(0.005, 0.005, 0.02), Vec3(0.005, 0.005, -0.02)};
  setup.tets.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  setup.obstacles = fixture::ring_boxes(0.1, 0.02, 0.01, 8);
  setup.loop.tools = {{Vec3(0.1, 0, 0), Vec3(0, 0.1, 0), Vec3(-0.1, 0, 0), Vec3(0, -0.1, 0)}};
  EscapeOptions o;
  o.trials = 1;
  o.sim_time = 0.01;
  o.deformable = true;
  EXPECT_EQ(run_escape_trials(setup, o).soft_links, 10);
  o.bending_links = false;
  EXPECT_EQ(run_escape_trials(setup, o).soft_links, 9);
  o.soft_iterations = 0;
  EXPECT_THROW(run_escape_trials(setup, o), InputError);
}

TEST(EscapeDeformable, TooSoftWidePartsSqueezeThroughAndAreReportedAsSuch) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.0125, kCagingRadius);
  EscapeOptions o = soft_options();
  o.keep_wide_parts = false;  // only the bar's core is kept: outside the neck's deformation class
  o.stiffness = 0.05;
  o.force = 50;
  const EscapeReport report = run_escape_trials(setup, o);
  EXPECT_GE(report.escapes, 2);
  EXPECT_EQ(report.escapes_keeping_feature, 0);  // every escape shrank a wide part
  for (const auto& r : report.results) {
    if (r.escaped) {
      EXPECT_LT(r.min_wide_part, kCagingRadius);
    }
  }
}

TEST(EscapeDeformable, OpenedRingLetsTheSoftDumbbellEscape) {
  const EscapeSetup setup = fixture::dumbbell_in_ring(kDumbbell, 0.0125, kOpenRadius);
  EscapeOptions o = soft_options();
  o.trials = 2;
  const EscapeReport report = run_escape_trials(setup, o);
  EXPECT_EQ(report.escapes, 2);
}

namespace {

nlohmann::json ring_json(double inner_radius, double z) {
  nlohmann::json boxes = nlohmann::json::array();
  for (OrientedBox b : fixture::ring_boxes(inner_radius, 0.02, 0.01, 8)) {
    b.center.z() += z;
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) rows.push_back(to_json(Vec3(b.rotation.row(i).transpose())));
    boxes.push_back({{"center", to_json(b.center)},
                     {"rotation", rows},
                     {"half_extents", to_json(b.half_extents)}});
  }
  return {{"boxes", boxes}};
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

TEST(EscapeCli, CagedAndOpenedProceduralDumbbellAndBadBoxes) {
  const std::string dir = cagebench::testing::fresh_temp_dir("escape");
  // The procedural dumbbell stands on z = 0 with its bar's middle at z = 0.15.
  write_mesh(dir + "/dumbbell.off", make_procedural("dumbbell", {}, 24).mesh);
  write_text(dir + "/ring.json", ring_json(kCagingRadius, 0.15).dump());
  write_text(dir + "/open.json", ring_json(kOpenRadius, 0.15).dump());
  Loop loop = fixture::circle_loop(kCagingRadius);
  for (Vec3& p : loop.tools[0]) p.z() = 0.15;
  write_text(dir + "/loop.json", to_json(loop).dump());
  const std::string common = cagebench::testing::shell_quote(dir + "/dumbbell.off") + " --loop " +
                             cagebench::testing::shell_quote(dir + "/loop.json") +
                             " --cell-size 0.02";
  const auto run = cagebench::testing::run_cagebench(
      "escape " + common + " --boxes " + cagebench::testing::shell_quote(dir + "/ring.json") +
      " --open-boxes " + cagebench::testing::shell_quote(dir + "/open.json") +
      " --trials 3 --sim-time 1.5 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_GE(j["opened"]["escapes"], 2);
  EXPECT_EQ(j["opened"]["escape_seeds"].size(), j["opened"]["escapes"].get<std::size_t>());

  write_text(dir + "/bad.json",
             R"({"boxes": [{"center": [0, 0, 0], "half_extents": [0.1, -1, 0.1]}]})");
  const auto bad = cagebench::testing::run_cagebench(
      "escape " + common + " --boxes " + cagebench::testing::shell_quote(dir + "/bad.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("half_extents"), std::string::npos) << bad.err;
}

TEST(EscapeCli, PR2GripperAroundTheBarCagesAndOpenedLetsGo) {
  const std::string dir = cagebench::testing::fresh_temp_dir("escape_gripper");
  write_mesh(dir + "/dumbbell.off", make_procedural("dumbbell", {}, 24).mesh);
  // The palm's plane z = 0 holds the caging loop; at phi = 0.15 the fingertip gap (0.027) is
  // narrower than the bar (0.03), the window is wide enough for it.
  write_text(dir + "/grip.json",
             R"({"grippers": [{"palm": {"position": [-0.1435, 0, 0.15]}, "phi": 0.15}]})");
  const auto run = cagebench::testing::run_cagebench(
      "escape " + cagebench::testing::shell_quote(dir + "/dumbbell.off") + " --grippers " +
      cagebench::testing::shell_quote(dir + "/grip.json") +
      " --open-gripper --cell-size 0.02 --trials 3 --sim-time 1.2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_GE(j["opened"]["escapes"], 2);
}

// The wine glass's surface loop around its stem, certified by the disc condition (the foot and
// the bowl's flat bottom hold discs wider than the loop can pass), made a wire: it holds the
// glass under the shakes, and the same wire with half of it left out lets the glass go.
TEST(EscapeCli, WineGlassDiscCertifiedLoopAsAWireHoldsAndOpenedLetsGo) {
  const std::string dir = cagebench::testing::fresh_temp_dir("escape_wire");
  const std::string mesh = cagebench::testing::shell_quote(dir + "/wineglass.off");
  ASSERT_EQ(cagebench::testing::run_cagebench("object wineglass --out " + mesh).exit_code, 0);
  const auto loops = cagebench::testing::run_cagebench("loops " + mesh + " --json");
  ASSERT_EQ(loops.exit_code, 0) << loops.err;
  write_text(dir + "/loops.json", loops.out);
  const auto report = nlohmann::json::parse(loops.out);
  std::optional<std::size_t> disc;
  for (std::size_t i = 0; i < report["loops"].size() && !disc; ++i)
    if (report["loops"][i]["certificate"]["theorem"] == "Theorem 2 (disc)") disc = i;
  ASSERT_TRUE(disc) << "no loop certified by the disc condition";
  const auto run = cagebench::testing::run_cagebench(
      "escape " + mesh + " --wire " + cagebench::testing::shell_quote(dir + "/loops.json") +
      " --loop-index " + std::to_string(*disc) + " --trials 3 --sim-time 1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_EQ(j["caged"]["initial_overlap"], 0);  // the wire starts clear of the surface
  EXPECT_GE(j["opened"]["escapes"], 2);
  EXPECT_GT(j["wire"]["radius"].get<double>(), 0);
}

TEST(EscapeCli, SynthJsonIsAPosesFileForTheScenesObject) {
  const std::string dir = cagebench::testing::fresh_temp_dir("escape_synth_poses");
  const std::string scene =
      cagebench::testing::shell_quote(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json");
  const auto synth = cagebench::testing::run_cagebench("synth " + scene + " --json");
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  ASSERT_TRUE(nlohmann::json::parse(synth.out)["caged"].get<bool>());
  write_text(dir + "/synth.json", synth.out);
  const auto object = cagebench::testing::run_cagebench(
      "object " + scene + " --out " + cagebench::testing::shell_quote(dir + "/dumbbell.off"));
  ASSERT_EQ(object.exit_code, 0) << object.err;
  const auto run = cagebench::testing::run_cagebench(
      "escape " + cagebench::testing::shell_quote(dir + "/dumbbell.off") + " --grippers " +
      cagebench::testing::shell_quote(dir + "/synth.json") +
      " --open-gripper --cell-size 0.02 --trials 4 --sim-time 1.2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  // Held by the synthesised poses; a misread pose (the palm elsewhere) would let it fall free.
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_GE(j["opened"]["escapes"], 1);
}
