// Handles in synthesis, suites and images. Cages through a handle: the mug scene's hole is a
// synthesis candidate, one PR2 hand closes its fingertips inside the hole around the handle's tube,
// and the handle linking certificate (verify_handle, unchanged) certifies the loop read off the
// hand: lk(l, h) = +-1 with the interior loop h. The same hand pulled back out of the handle is
// undecided (lk = 0), no attempt with lk = 0 is ever certified, and in the shake trials the
// certified cage holds the mug while the opened gripper and the pulled-back hand let it go. Scenes
// name "handles" among their feature kinds, the suite's tables get handle rows, and render draws a
// handles report.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/world.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cagebench {
namespace {

struct HandleScene {
  Scene scene;
  SurfaceMesh mesh;
  GripperModel model;
  SceneSynthesis synthesis;
};

// The mug scene's synthesis with the scene's own seed and the command's defaults.
const HandleScene& mug() {
  static const HandleScene s = [] {
    HandleScene m;
    m.scene = load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/mug_handle.json");
    m.mesh = scene_object_mesh(m.scene);
    m.model = load_gripper(default_gripper_path());
    m.synthesis = synthesize_scene(m.scene, m.mesh, m.model, SceneSynthesisOptions{});
    return m;
  }();
  return s;
}

const Polyline& interior_loop(const HandleScene& s) {
  return std::get<HandleFeature>(*s.synthesis.feature()).interior.points;
}

// The caged pose moved back along its approach direction by `distance`: the fingertips leave
// the hole, the fingers as they closed.
GripperPose pulled_back(const GripperPose& pose, double distance) {
  GripperPose back = pose;
  back.palm.translation() -= distance * pose.palm.linear().col(0);
  return back;
}

TEST(HandleSynth, MugIsCagedThroughItsHandleByTheHandleLinkingCertificate) {
  const HandleScene& s = mug();
  ASSERT_EQ(s.synthesis.features.size(), 1u);  // one hole, no neck or fork asked for
  ASSERT_TRUE(is_handle(s.synthesis.features.front()));
  const CertifiedSynthesis& c = s.synthesis.synthesis;
  ASSERT_TRUE(c.result.caged);
  ASSERT_EQ(c.result.poses.size(), 1u);
  EXPECT_TRUE(c.certificate.is_handle());
  EXPECT_EQ(c.certificate.theorem.kind, TheoremKind::kHandleLinking);
  EXPECT_EQ(std::abs(c.certificate.handle.lk), 1);

  // From scratch: the loop read off the hand again, certified on the mesh, and its linking
  // number with h computed directly.
  const Loop loop = caging_loop(s.model, c.result.poses[0]);
  const Polyline& h = interior_loop(s);
  const Certificate again = verify_handle(s.mesh, loop, h);
  EXPECT_EQ(again.verdict, Verdict::kCaged) << (again.reasons.empty() ? "" : again.reasons[0]);
  EXPECT_FALSE(again.penetrates);
  EXPECT_LT(again.gap_reach, again.epsilon);
  const LinkingResult lk = linking_number(loop_polygon(loop), h);
  ASSERT_FALSE(lk.curves_intersect);
  EXPECT_EQ(std::abs(lk.linking_number), 1);
  EXPECT_EQ(lk.linking_number, again.handle.lk);
  GripperWorld world(s.mesh, s.model);
  EXPECT_LE(penetration_depth(world, c.result.poses[0]), 1e-3);

  // A loop that does not pass through the hole (lk = 0) is never certified.
  int unlinked = 0;
  for (const Certificate& attempt : c.certificates)
    if (attempt.handle.points > 0 && attempt.handle.lk == 0 && !attempt.handle.curves_intersect) {
      ++unlinked;
      EXPECT_FALSE(attempt.caged());
    }
  EXPECT_GT(unlinked, 0);  // the search met such loops (fingers beside the handle)
}

TEST(HandleSynth, TheHandPulledBackOutOfTheHandleIsUndecided) {
  const HandleScene& s = mug();
  ASSERT_TRUE(s.synthesis.synthesis.result.caged);
  const GripperPose back = pulled_back(s.synthesis.synthesis.result.poses[0], 0.08);
  const Certificate c = verify_handle(s.mesh, caging_loop(s.model, back), interior_loop(s));
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(c.handle.lk, 0);
  EXPECT_FALSE(c.handle.curves_intersect);
}

TEST(HandleSynth, TheSameSeedGivesTheSameCage) {
  const HandleScene& s = mug();
  const SceneSynthesis again = synthesize_scene(s.scene, s.mesh, s.model, SceneSynthesisOptions{});
  ASSERT_TRUE(again.synthesis.result.caged);
  EXPECT_EQ(again.synthesis.result.attempts.size(), s.synthesis.synthesis.result.attempts.size());
  EXPECT_EQ(again.synthesis.result.poses[0].phi, s.synthesis.synthesis.result.poses[0].phi);
  EXPECT_TRUE((again.synthesis.result.poses[0].palm.matrix().array() ==
               s.synthesis.synthesis.result.poses[0].palm.matrix().array())
                  .all());
}

EscapeOptions shake(int trials, double seconds) {
  EscapeOptions o;
  o.trials = trials;
  o.seed = 1;
  o.sim_time = seconds;
  return o;
}

TEST(HandleSynth, TheCageHoldsTheMugInTheShakeAndLettingGoReleasesIt) {
  const HandleScene& s = mug();
  TetOptions tet_options;
  tet_options.cell_size = 3 * default_cell_size(s.mesh);
  const TetMesh solid = tetrahedralize(s.mesh, tet_options);
  const TetMesh tets{solid.vertices, solid.tets, {}, {}};

  const EscapeSetup caged = synthesis_escape_setup(s.mesh, tets, s.model, s.synthesis);
  ASSERT_FALSE(caged.obstacles.empty());
  ASSERT_EQ(caged.features.size(), 1u);  // h, kept
  const EscapeReport held = run_escape_trials(caged, shake(4, 1.5));
  EXPECT_EQ(held.initial_overlap, 0);
  EXPECT_EQ(held.unstable, 0);
  EXPECT_EQ(held.escapes, 0);
  EXPECT_LT(held.max_distance, 0.05);  // the tube stays in the hand's window

  const EscapeSetup open = synthesis_escape_setup(s.mesh, tets, s.model, s.synthesis, true);
  const EscapeReport released = run_escape_trials(open, shake(4, 2));
  EXPECT_EQ(released.initial_overlap, 0);
  EXPECT_GE(released.escapes, 3);

  // The same closed hand pulled back out of the hole holds nothing.
  SceneSynthesis out = s.synthesis;
  out.synthesis.result.poses[0] = pulled_back(out.synthesis.result.poses[0], 0.08);
  const EscapeSetup beside = synthesis_escape_setup(s.mesh, tets, s.model, out);
  const EscapeReport let_go = run_escape_trials(beside, shake(4, 2));
  EXPECT_EQ(let_go.initial_overlap, 0);
  EXPECT_GE(let_go.escapes, 3);
}

TEST(HandleSynth, CommandsReportTheHandleCage) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/mug_handle.json";
  const auto synth = testing::run_cagebench("synth " + testing::shell_quote(scene) + " --json");
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const auto j = nlohmann::json::parse(synth.out);
  EXPECT_EQ(j["feature"], "handle");
  EXPECT_EQ(j["caged"], true);
  EXPECT_EQ(j["certificate"]["theorem"], "Handle linking (gap reach)");
  EXPECT_EQ(std::abs(j["certificate"]["handle"]["lk"].get<int>()), 1);
  EXPECT_GE(j["feature_value"]["interior_loop"].size(), 3u);

  const auto escape = testing::run_cagebench("escape " + testing::shell_quote(scene) +
                                             " --trials 2 --sim-time 1.5 --json");
  ASSERT_EQ(escape.exit_code, 0) << escape.err;
  const auto e = nlohmann::json::parse(escape.out);
  EXPECT_EQ(e["certified"], true);
  EXPECT_EQ(e["caged"]["escapes"], 0);
  EXPECT_EQ(e["opened"]["trials"], 2);
}

TEST(HandleSynth, SceneFilesNameHandlesAmongTheFeatureKinds) {
  const std::string dir = testing::fresh_temp_dir("handle_scene");
  const auto scene_with = [&](const nlohmann::json& find) {
    const std::string path = dir + "/s.json";
    std::ofstream(path)
        << nlohmann::json{{"object", {{"recipe", "mug"}}}, {"features", {{"find", find}}}}.dump();
    return path;
  };
  const Scene handles_only = load_scene(scene_with({"handles"}));
  EXPECT_TRUE(handles_only.features.handles);
  EXPECT_FALSE(handles_only.features.necks);
  EXPECT_FALSE(handles_only.features.forks);
  EXPECT_FALSE(load_scene(scene_with({"necks", "forks"})).features.handles);
  EXPECT_THROW(load_scene(scene_with({"handles", "handles"})), InputError);
  EXPECT_THROW(load_scene(scene_with({"holes"})), InputError);
  std::filesystem::remove_all(dir);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The suite on the mug scene: a Handles table row (genus 1, one interior loop), a synthesis row
// whose feature is the handle, certified by Handle linking, an image with the hand drawn, and
// `table` regenerating the same tables from results.json.
TEST(HandleSynth, SuiteTablesHoldTheHandleRows) {
  const std::string dir = testing::fresh_temp_dir("handle_suite");
  const std::string suite = dir + "/handle.suite.json";
  std::ofstream(suite) << nlohmann::json{
      {"name", "handle"},
      {"scenes", {std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/mug_handle.json"}},
      {"stages", {"features", "synthesis", "images"}},
      {"synthesis",
       {{"methods", {"region"}},
        {"seeds", 1}}}}.dump();
  const auto run = testing::run_cagebench("suite " + testing::shell_quote(suite) + " --out " +
                                          testing::shell_quote(dir + "/out") + " --jobs 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto results = nlohmann::json::parse(read_text(dir + "/out/results.json"));
  const auto& scene = results["scenes"][0];
  EXPECT_EQ(scene["features"]["handles"]["genus"], 1);
  EXPECT_EQ(scene["features"]["handles"]["interior_inside"], 1);
  EXPECT_EQ(scene["synthesis"]["methods"][0]["feature"], "handle");
  EXPECT_EQ(scene["synthesis"]["methods"][0]["caged"], true);
  EXPECT_EQ(scene["images"]["grippers"], true);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/out/images/mug_handle.png"));

  const std::string tables = read_text(dir + "/out/tables.md");
  EXPECT_NE(tables.find("### Handles"), std::string::npos);
  EXPECT_NE(tables.find("| mug_handle | 1 | 1 | 1 | 0 | 0 |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| mug_handle | region | pr2 | 1 | handle | 1 | 1 |"), std::string::npos);
  EXPECT_NE(tables.find("| caged | Handle linking (gap reach) |"), std::string::npos);
  EXPECT_EQ(tables.find("### Necks"), std::string::npos);  // no neck searched

  const auto again = testing::run_cagebench("table " + testing::shell_quote(dir + "/out") +
                                            " --out " + testing::shell_quote(dir + "/again"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(dir + "/again/tables.md"), tables);
  std::filesystem::remove_all(dir);
}

// render --handle draws every interior loop of a handles report (two on the two-ring object),
// and the image is not the one drawn without them.
TEST(HandleSynth, RenderDrawsTheHandlesOfAReport) {
  const std::string dir = testing::fresh_temp_dir("handle_render");
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/two_rings.json";
  const auto report = testing::run_cagebench("handles " + testing::shell_quote(scene) + " --json");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  std::ofstream(dir + "/h.json") << report.out;
  const auto with = testing::run_cagebench("render " + testing::shell_quote(scene) + " --handle " +
                                           testing::shell_quote(dir + "/h.json") + " --out " +
                                           testing::shell_quote(dir + "/with.png") + " --json");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  const auto j = nlohmann::json::parse(with.out);
  ASSERT_EQ(j["drawn"]["handles"].size(), 2u);
  for (const auto& h : j["drawn"]["handles"]) EXPECT_GE(h["points"].get<int>(), 3);
  const auto without = testing::run_cagebench("render " + testing::shell_quote(scene) + " --out " +
                                              testing::shell_quote(dir + "/without.png"));
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_NE(read_text(dir + "/with.png"), read_text(dir + "/without.png"));
  const auto bad = testing::run_cagebench("render " + testing::shell_quote(scene) + " --handle " +
                                          testing::shell_quote(dir + "/none.json") + " --out " +
                                          testing::shell_quote(dir + "/bad.png"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cagebench
