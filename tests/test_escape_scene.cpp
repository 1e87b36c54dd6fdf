// Escape trials on the synthesised cages of the synthesis scenes: the dumbbell (one PR2 hand
// around its bar, Theorem 2 with Corollary 1) and the monitor (two hands around its double fork,
// Proposition 2). The certified cage holds the object, rigid and deformable (at least 10% strain);
// the opened-gripper control lets it go; wide parts too soft to keep their size (outside the
// neck's deformation class) let the soft dumbbell squeeze through, and the report says so.

#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

using namespace cagebench;

namespace {

struct SynthesisedScene {
  SurfaceMesh mesh;
  GripperModel model;
  SceneSynthesis synthesis;
  TetMesh tets;       // rigid trials
  TetMesh soft_tets;  // deformable trials: the suite's soft body (escape_cell_size)
};

// The scene's cage synthesised with its own seed and hands; the rigid trials' tet mesh at three
// times the default cell size (coarser than the command's, to keep the trials quick), the soft
// body's as the suite and `cagebench escape --deformable` mesh it.
SynthesisedScene synthesise(const std::string& name) {
  const Scene scene = load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + name + ".json");
  SynthesisedScene s;
  s.mesh = scene_object_mesh(scene);
  s.model = load_gripper(default_gripper_path());
  s.synthesis = synthesize_scene(scene, s.mesh, s.model, SceneSynthesisOptions{});
  TetOptions tet_options;
  tet_options.cell_size = 3 * default_cell_size(s.mesh);
  const TetMesh tets = tetrahedralize(s.mesh, tet_options);
  s.tets = TetMesh{tets.vertices, tets.tets, {}, {}};
  tet_options.cell_size = escape_cell_size(s.mesh, true);
  const TetMesh soft = tetrahedralize(s.mesh, tet_options);
  s.soft_tets = TetMesh{soft.vertices, soft.tets, {}, {}};
  return s;
}

// The documented bounds on a trial's largest tet-edge strain (docs/cli.md, escape): below 1 on a
// solid object, below 10 on a thin-walled one (a wall one tet across), where the load of the
// soft wall concentrates on the few links at the roots of the kept feature's rigid core.
constexpr double kSolidStrainBound = 1.0;
constexpr double kThinWallStrainBound = 10.0;

EscapeOptions rigid_options(int trials) {
  EscapeOptions o;
  o.trials = trials;
  o.seed = 1;
  o.sim_time = 1.5;
  return o;
}

EscapeOptions soft_options(int trials) {
  EscapeOptions o;
  o.trials = trials;
  o.seed = 1;
  o.sim_time = 1.5;
  o.deformable = true;
  return o;
}

void expect_same_results(const EscapeReport& a, const EscapeReport& b) {
  ASSERT_EQ(a.results.size(), b.results.size());
  EXPECT_EQ(a.escapes, b.escapes);
  EXPECT_EQ(a.max_distance, b.max_distance);  // bit for bit
  EXPECT_EQ(a.max_strain, b.max_strain);
  EXPECT_EQ(a.min_wide_part, b.min_wide_part);
  EXPECT_EQ(a.sim_time, b.sim_time);
  for (std::size_t i = 0; i < a.results.size(); ++i) {
    const TrialResult &x = a.results[i], &y = b.results[i];
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.escaped, y.escaped);
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.max_distance, y.max_distance);
    EXPECT_EQ(x.max_strain, y.max_strain);
    EXPECT_EQ(x.min_wide_part, y.min_wide_part);
    EXPECT_EQ(x.final_position, y.final_position);
  }
}

}  // namespace

TEST(EscapeScene, DumbbellCertifiedCageHoldsRigidAndTheOpenedGripperLetsGo) {
  const SynthesisedScene s = synthesise("dumbbell");
  const EscapeConfiguration config = escape_configuration(s.synthesis);
  ASSERT_TRUE(config.certified);
  ASSERT_EQ(config.poses.size(), 1u);
  EXPECT_EQ(config.certificate->verdict, Verdict::kCaged);

  const EscapeSetup caged = synthesis_escape_setup(s.mesh, s.tets, s.model, s.synthesis);
  ASSERT_FALSE(caged.obstacles.empty());
  ASSERT_EQ(caged.features.size(), 1u);  // the neck
  const EscapeReport held = run_escape_trials(caged, rigid_options(4));
  EXPECT_EQ(held.initial_overlap, 0);
  EXPECT_EQ(held.unstable, 0);
  EXPECT_EQ(held.escapes, 0);
  // The bar stays in the gripper's window: never farther from the loop than the ball's radius.
  EXPECT_LT(held.max_distance, 0.05);

  const EscapeSetup open = synthesis_escape_setup(s.mesh, s.tets, s.model, s.synthesis, true);
  EscapeOptions control = rigid_options(4);
  control.sim_time = 2;
  const EscapeReport released = run_escape_trials(open, control);
  EXPECT_EQ(released.initial_overlap, 0);
  EXPECT_GE(released.escapes, 3);  // most trials
  for (const TrialResult& t : released.results)
    if (t.escaped) {
      EXPECT_GT(t.max_distance, released.threshold);
    }

  // Same seed, same report (but wall times): the caged run again.
  expect_same_results(held, run_escape_trials(caged, rigid_options(4)));
}

TEST(EscapeScene, DumbbellDeformableKeepsItsNeckWhileDeformingAndTooSoftWidePartsEscape) {
  const SynthesisedScene s = synthesise("dumbbell");
  const EscapeSetup caged = synthesis_escape_setup(s.mesh, s.soft_tets, s.model, s.synthesis);
  const EscapeReport held = run_escape_trials(caged, soft_options(2));
  EXPECT_EQ(held.unstable, 0);
  EXPECT_EQ(held.escapes, 0);
  EXPECT_EQ(held.deformed_trials, held.trials);
  for (const TrialResult& t : held.results) {
    EXPECT_GE(t.max_strain, 0.10);               // really deformed
    EXPECT_LT(t.max_strain, kSolidStrainBound);  // and plausibly: a solid object
    EXPECT_TRUE(t.kept_feature);                 // inside the neck's deformation class
  }
  expect_same_results(held, run_escape_trials(caged, soft_options(2)));
  EXPECT_GE(held.min_wide_part, 0.8 * held.initial_wide_part);

  // The balls as ordinary material five times softer, pushed harder (50 N): outside the
  // deformation class, they squeeze through the window.
  EscapeOptions too_soft = soft_options(2);
  too_soft.keep_wide_parts = false;
  too_soft.stiffness = 0.01;
  too_soft.force = 50;
  too_soft.sim_time = 2;
  const EscapeReport squeezed = run_escape_trials(caged, too_soft);
  EXPECT_GE(squeezed.escapes, 2);
  EXPECT_EQ(squeezed.escapes_keeping_feature, 0);  // each escape shrank a wide part
  for (const TrialResult& t : squeezed.results)
    if (t.escaped) {
      EXPECT_LT(t.min_wide_part, 0.8 * squeezed.initial_wide_part);
    }

  // The opened gripper lets the soft dumbbell go as well.
  const EscapeSetup open = synthesis_escape_setup(s.mesh, s.soft_tets, s.model, s.synthesis, true);
  EscapeOptions control = soft_options(2);
  control.sim_time = 2;
  EXPECT_GE(run_escape_trials(open, control).escapes, 1);
}

TEST(EscapeScene, MonitorTwoHandCageHoldsRigidAndLettingGoReleasesIt) {
  const SynthesisedScene s = synthesise("monitor_two_hands");
  const EscapeConfiguration config = escape_configuration(s.synthesis);
  ASSERT_TRUE(config.certified);
  ASSERT_EQ(config.poses.size(), 2u);
  EXPECT_EQ(to_string(config.certificate->theorem), "Proposition 2");
  const EscapeSetup caged = synthesis_escape_setup(s.mesh, s.tets, s.model, s.synthesis);
  EXPECT_EQ(caged.features.size(), 2u);  // the fork's two paths
  const EscapeReport held = run_escape_trials(caged, rigid_options(3));
  EXPECT_EQ(held.initial_overlap, 0);
  EXPECT_EQ(held.escapes, 0);
  const EscapeSetup open = synthesis_escape_setup(s.mesh, s.tets, s.model, s.synthesis, true);
  EXPECT_LT(open.obstacles.size(), caged.obstacles.size());  // the second hand let go
  EscapeOptions control = rigid_options(3);
  control.sim_time = 2;
  EXPECT_GE(run_escape_trials(open, control).escapes, 2);
}

TEST(EscapeScene, MugHandleDeformableCageHoldsWithAThinWallsStrainBoundAndTheControlEscapes) {
  const SynthesisedScene s = synthesise("mug_handle");
  const EscapeConfiguration config = escape_configuration(s.synthesis);
  ASSERT_TRUE(config.certified);
  EscapeOptions options = soft_options(2);
  options.sim_time = 1;  // the default suite's trials
  const EscapeSetup caged = synthesis_escape_setup(s.mesh, s.soft_tets, s.model, s.synthesis);
  const EscapeReport held = run_escape_trials(caged, options);
  EXPECT_EQ(held.unstable, 0);
  EXPECT_EQ(held.escapes, 0);
  EXPECT_EQ(held.deformed_trials, held.trials);
  for (const TrialResult& t : held.results) {
    EXPECT_TRUE(std::isfinite(t.max_strain));
    EXPECT_LT(t.max_strain, kThinWallStrainBound);
  }
  const EscapeSetup open = synthesis_escape_setup(s.mesh, s.soft_tets, s.model, s.synthesis, true);
  EXPECT_EQ(run_escape_trials(open, options).escapes, 2);
}

TEST(EscapeScene, CommandSynthesisesTheCageAndRunsTrialsAndControl) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json";
  const auto run = cagebench::testing::run_cagebench(
      "escape " + cagebench::testing::shell_quote(scene) + " --trials 2 --sim-time 1.5 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["verdict"], "caged");
  // The closed gripper's pads meet up to rounding: the loop is closed, no Corollary 1.
  EXPECT_EQ(j["theorem"], "Theorem 2");
  EXPECT_EQ(j["caged"]["trials"], 2);
  EXPECT_EQ(j["caged"]["escapes"], 0);
  EXPECT_EQ(j["opened"]["trials"], 2);
  EXPECT_EQ(j["opened"]["escape_seeds"].size(), j["opened"]["escapes"].get<std::size_t>());
  EXPECT_GT(j["caged"]["sim_time_per_trial"].get<double>(), 0);

  const auto bad = cagebench::testing::run_cagebench(
      "escape " + cagebench::testing::shell_quote(scene) + " --hands 3");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(EscapeScene, UncertifiedSynthesisTestsTheLastVerifiedAttemptAndSaysSo) {
  const GripperModel model = load_gripper(default_gripper_path());
  SceneSynthesis s;
  Neck neck;
  neck.path = {Vec3(0, 0, -0.1), Vec3(0, 0, 0.1)};
  neck.epsilon = 0.01;
  neck.d = 0.04;
  s.features = {neck};
  GripperPose pose;
  pose.palm.translation() = Vec3(-0.14, 0, 0);
  pose.phi = 0.1;
  Attempt verified, refused_start;
  verified.poses = {pose};
  s.synthesis.result.attempts = {verified, refused_start};  // the second has no configuration
  s.synthesis.certificate_of = {0, -1};
  Certificate refusal;
  refusal.theorem.kind = TheoremKind::kTheorem2;
  refusal.reasons = {"gap epsilon' = 0.02 is not below epsilon = 0.01 (Corollary 1)"};
  s.synthesis.certificates = {refusal};
  s.synthesis.site_feature = {0};

  const EscapeConfiguration config = escape_configuration(s);
  EXPECT_FALSE(config.certified);
  EXPECT_EQ(config.attempt, 0);
  ASSERT_EQ(config.poses.size(), 1u);
  ASSERT_NE(config.certificate, nullptr);
  EXPECT_EQ(config.certificate->verdict, Verdict::kUndecided);
  EXPECT_EQ(config.feature, &s.features[0]);
  const TetMesh tets{{Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0, 0, 0.01)},
                     {{0, 1, 2, 3}},
                     {},
                     {}};
  const EscapeSetup setup = synthesis_escape_setup(boundary_surface(tets), tets, model, s);
  EXPECT_EQ(setup.obstacles.size(), link_boxes(model, pose).size());
  EXPECT_EQ(setup.loop.tools.size(), caging_loop(model, pose).tools.size());
  ASSERT_EQ(setup.features.size(), 1u);
  EXPECT_EQ(setup.features[0].end_radius, 0.04);

  s.synthesis.certificate_of = {-1, -1};  // nothing reached the verifier: nothing to test
  EXPECT_TRUE(escape_configuration(s).poses.empty());
  EXPECT_TRUE(synthesis_escape_setup(boundary_surface(tets), tets, model, s).obstacles.empty());
}
