// The typed stage results a suite's tables read: each JSON form reads back to the same JSON, a
// scene file without a field the tables need is an InputError naming the file and the field, and
// the tables show the cells of a hand-made scene result; results and neck files of the wrong
// shape given to the commands are bad input (exit 2, one line naming the file).

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/stage_results.hpp"
#include "cagebench/bench/suite.hpp"
#include "cagebench/tests/theorem_fixture.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace cagebench::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cagebench::testing::theorem;

CertificateSummary certificate(Verdict verdict, const Theorem& t) {
  CertificateSummary c;
  c.verdict = verdict;
  c.theorem = t;
  c.gap = 0.0025;
  c.gap_reach = 0.0011;
  c.epsilon = 0.004;
  return c;
}

Neck neck(double d, double epsilon) {
  Neck n;
  n.path = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.02, 0.001, 0)};
  n.d = d;
  n.epsilon = epsilon;
  n.persistence = 0.003;
  return n;
}

DoubleFork fork(double d) {
  DoubleFork f;
  f.p = {Vec3(0, 0, 0), Vec3(0, 0.1, 0)};
  f.p_prime = {Vec3(0.1, 0, 0), Vec3(0.1, 0.1, 0.05)};
  f.d = d;
  f.epsilon = 0.002;
  f.central = {Vec3(0.05, 0.05, 0)};
  return f;
}

Loop square_loop() {
  Loop loop;
  loop.tools = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {Vec3(0, 1, 0), Vec3(0, 0, 0)}};
  return loop;
}

FeaturesStageResult features_with_necks_and_forks() {
  FeaturesStageResult f;
  f.surface_vertices = 500;
  f.surface_faces = 996;
  NeckStageResult necks;
  necks.necks = {neck(0.012, 0.005), neck(0.008, 0.002)};
  necks.tet_vertices = 1234;
  necks.min_d = 0.001;
  necks.tetrahedralisation_ms = 300.3;
  necks.necks_ms = 12.5;
  f.necks = necks;
  ForkStageResult forks;
  forks.forks = {fork(0.03)};
  forks.skeleton_vertices = 77;
  forks.skeleton_ms = 410.0;
  forks.forks_ms = 0.375;
  f.forks = forks;
  return f;
}

LoopStageEntry loop_entry(FeatureKind kind, std::size_t index, bool found, double length) {
  LoopStageEntry e;
  e.kind = kind;
  e.feature_index = index;
  e.found = found;
  e.length = length;
  e.candidates = 3;
  e.certificate = certificate(found ? Verdict::kCaged : Verdict::kUndecided,
                              theorem(TheoremKind::kTheorem2, true));
  e.timing_ms = 4.25 + static_cast<double>(index);
  if (!found) e.reason = "the loop is not simple";
  e.loop = square_loop();
  return e;
}

SynthesisMethodResult caged_method() {
  SynthesisMethodResult m;
  m.method = SynthesisMethod::kRegion;
  m.hands = 2;
  m.candidates = 4;
  SynthesisSeedResult first;
  first.seed = 7;
  first.caged = true;
  first.attempts = 17;
  first.timing_ms = 103.5;
  first.theorem = theorem(TheoremKind::kTheorem2, true, true, true);
  SynthesisSeedResult second;
  second.seed = 8;
  second.caged = false;
  second.attempts = 40;
  second.timing_ms = 250.0;
  second.stop = SearchStop::kAttemptBudget;
  m.seeds = {first, second};
  m.caged_seeds = 1;
  m.success_rate = 0.5;
  m.attempts = 28;
  m.time_per_cage_ms = 103.5;
  m.feature = FeatureKind::kNeck;
  m.seed = 7;
  m.caged = true;
  m.certificate = certificate(Verdict::kCaged, theorem(TheoremKind::kTheorem2, true, true, true));
  m.penetration_mm = 0.75;
  return m;
}

SynthesisMethodResult uncaged_method() {
  SynthesisMethodResult m;
  m.method = SynthesisMethod::kLoop;
  m.hands = 1;
  m.candidates = 0;
  SynthesisSeedResult only;
  only.seed = 7;
  only.attempts = 702;
  only.timing_ms = 912.5;
  only.stop = SearchStop::kStopCondition;
  m.seeds = {only};
  m.attempts = 702;
  m.seed = 7;
  m.failure_reason = "gap epsilon' # not below epsilon # (650 of 702 attempts)";
  return m;
}

EscapeTrialsResult trials(int count, int escapes, bool deformable) {
  EscapeTrialsResult t;
  t.trials = count;
  t.escapes = escapes;
  t.deformable = deformable;
  t.trial_ms = deformable ? 2500.4 : 130.3;
  if (deformable) {
    t.deformed_trials = 1;
    t.max_strain = 0.125;
  }
  return t;
}

EscapeStageResult escape_with_every_part() {
  EscapeStageResult e;
  e.method = SynthesisMethod::kRegion;
  e.seed = 7;
  e.configuration = "certified cage";
  e.tet_vertices = 900;
  e.cell_size = 0.004;
  e.tetrahedralisation_ms = 55.5;
  e.rigid = trials(8, 0, false);
  e.deformable = trials(2, 1, true);
  e.control_rigid = trials(8, 8, false);
  e.control_deformable = trials(2, 2, true);
  return e;
}

SceneResult full_scene() {
  SceneResult s;
  s.scene = "toy";
  s.index = 3;
  s.file = "scenes/toy.json";
  s.suite = "demo";
  s.seed = 7;
  s.complete = true;
  s.features = features_with_necks_and_forks();
  LoopsStageResult loops;
  // The table shows the first neck loop that verified (the second), the only fork loop.
  loops.loops = {loop_entry(FeatureKind::kNeck, 0, false, 0.25),
                 loop_entry(FeatureKind::kNeck, 1, true, 0.1),
                 loop_entry(FeatureKind::kDoubleFork, 0, false, 0.5)};
  s.loops = loops;
  SynthesisStageResult synthesis;
  synthesis.methods = {caged_method(), uncaged_method()};
  synthesis.candidates_from_features = true;
  synthesis.candidates_ms = 1.5;
  s.synthesis = synthesis;
  s.escape = escape_with_every_part();
  s.images = ImagesStageResult{"images/toy.png", true};
  return s;
}

// One intake result of each kind: as is, repaired, reconstructed, refused.
std::vector<IntakeStageResult> intakes() {
  IntakeStageResult as_is;
  as_is.report.format = "off";
  IntakeStageResult repaired;
  repaired.report = {IntakeKind::kRepaired,
                     "obj",
                     {"merged 12 duplicate vertices", "closed 1 hole"},
                     {0.00042, 0.0021},
                     0};
  IntakeStageResult reconstructed;
  reconstructed.report = {
      IntakeKind::kReconstructed, "xyz", {"reconstructed the surface"}, {0.0015, 0.0075}, 25000};
  IntakeStageResult refused;
  refused.refused = "s.json: object: m.off: not solid: 4 boundary edges, use --repair";
  return {as_is, repaired, reconstructed, refused};
}

// to_json, written out and parsed as a result file is, read back and written again: the same
// text (dump() tells integers from floating-point numbers, which == on JSON values does not).
template <class T, class Read>
void expect_round_trip(const T& value, Read read) {
  const json written = json::parse(to_json(value).dump());
  const T read_back = read(JsonField(written, "result.json"));
  EXPECT_EQ(to_json(read_back).dump(), written.dump());
}

TEST(StageResults, EveryResultReadsBackToTheSameJson) {
  expect_round_trip(
      certificate(Verdict::kCaged, theorem(TheoremKind::kProposition2, false, false, true)),
      certificate_summary_from_json);
  expect_round_trip(certificate(Verdict::kUndecided, Theorem{}), certificate_summary_from_json);
  expect_round_trip(features_with_necks_and_forks(), features_stage_from_json);
  FeaturesStageResult bare;
  bare.surface_vertices = 8;
  bare.surface_faces = 12;
  expect_round_trip(bare, features_stage_from_json);
  expect_round_trip(loop_entry(FeatureKind::kNeck, 0, true, 0.1), loop_stage_entry_from_json);
  LoopStageEntry without_loop = loop_entry(FeatureKind::kDoubleFork, 2, false, 0);
  without_loop.loop.reset();
  expect_round_trip(without_loop, loop_stage_entry_from_json);
  expect_round_trip(*full_scene().loops, loops_stage_from_json);
  expect_round_trip(caged_method().seeds[0], synthesis_seed_from_json);
  expect_round_trip(caged_method().seeds[1], synthesis_seed_from_json);
  // Results written before attempt budgets say only "stopped": the time limit stopped them.
  const json old_seed = {
      {"seed", 3}, {"caged", false}, {"attempts", 5}, {"timing_ms", 1.0}, {"stopped", true}};
  EXPECT_EQ(synthesis_seed_from_json(JsonField(old_seed, "seed")).stop, SearchStop::kStopCondition);
  expect_round_trip(caged_method(), synthesis_method_from_json);
  expect_round_trip(uncaged_method(), synthesis_method_from_json);
  expect_round_trip(*full_scene().synthesis, synthesis_stage_from_json);
  expect_round_trip(trials(8, 3, false), escape_trials_from_json);
  expect_round_trip(trials(2, 1, true), escape_trials_from_json);
  expect_round_trip(escape_with_every_part(), escape_stage_from_json);
  EscapeStageResult no_trials = escape_with_every_part();
  no_trials.configuration = "none";
  no_trials.rigid = no_trials.deformable = no_trials.control_rigid = no_trials.control_deformable =
      std::nullopt;
  expect_round_trip(no_trials, escape_stage_from_json);
  expect_round_trip(ImagesStageResult{"images/toy.png", false}, images_stage_from_json);
  expect_round_trip(full_scene(), scene_result_from_json);
  for (const IntakeStageResult& intake : intakes()) {
    expect_round_trip(intake, intake_stage_from_json);
    SceneResult with_intake = full_scene();
    with_intake.intake = intake;
    expect_round_trip(with_intake, scene_result_from_json);
  }
  SceneResult failed;
  failed.scene = "broken";
  failed.complete = true;
  failed.error = "broken.json: object.scale: expected a positive number";
  expect_round_trip(failed, scene_result_from_json);
}

TEST(StageResults, JsonHoldsTheKeysTheResultFilesHave) {
  const json scene = to_json(full_scene());
  EXPECT_EQ(scene["features"]["timing_ms"]["necks"], 12.5);
  EXPECT_EQ(scene["features"]["timing_ms"]["skeleton"], 410.0);
  EXPECT_EQ(scene["features"]["necks"][0]["ends"].size(), 2u);  // as to_json(Neck) writes it
  const json& loop = scene["loops"]["loops"][0];
  EXPECT_EQ(loop["kind"], "neck");
  EXPECT_EQ(loop["reason"], "the loop is not simple");
  EXPECT_EQ(loop["certificate"]["theorem"], "Theorem 2 (reach)");
  EXPECT_EQ(loop["loop"]["tools"].size(), 2u);
  EXPECT_FALSE(scene["loops"]["loops"][1].contains("reason"));  // found
  const json& region = scene["synthesis"]["methods"][0];
  EXPECT_EQ(region["certificate"]["theorem"], "Theorem 2 (reach) with Corollary 1 (gap reach)");
  EXPECT_EQ(region["seeds"][0]["theorem"], region["certificate"]["theorem"]);
  EXPECT_FALSE(region["seeds"][1].contains("theorem"));  // not caged
  const json& loop_method = scene["synthesis"]["methods"][1];
  EXPECT_TRUE(loop_method["time_per_cage_ms"].is_null());
  EXPECT_EQ(loop_method["feature"], "none");
  EXPECT_FALSE(loop_method.contains("certificate"));
  EXPECT_FALSE(loop_method.contains("penetration_mm"));
  EXPECT_EQ(scene["synthesis"]["candidates_from"], "features stage");
  EXPECT_EQ(scene["escape"]["deformable"]["deformed_trials"], 1);
  EXPECT_FALSE(scene["escape"]["rigid"].contains("max_strain"));
  EXPECT_EQ(scene["escape"]["timing_ms"]["tetrahedralisation"], 55.5);
}

TEST(StageResults, DetailsGoAroundTheTypedKeys) {
  const json typed = {{"a", 1}, {"o", {{"x", 1}}}, {"list", {{{"k", 1}}, {{"k", 2}}}}};
  const json details = {{"a", 99},
                        {"b", 2},
                        {"o", {{"x", 99}, {"y", 2}}},
                        {"list", {{{"k", 99}, {"extra", 1}}, {{"extra", 2}}}}};
  const json merged = merge_details(typed, details);
  EXPECT_EQ(merged, json::parse(R"({"a": 1, "b": 2, "o": {"x": 1, "y": 2},
                                    "list": [{"k": 1, "extra": 1}, {"k": 2, "extra": 2}]})"));
  // Arrays of different lengths are not merged.
  EXPECT_EQ(merge_details({{"list", {1, 2}}}, {{"list", {1, 2, 3}}}), json({{"list", {1, 2}}}));
}

TEST(StageResults, TablesShowTheCellsOfAHandMadeScene) {
  const std::vector<Table> tables = suite_tables({full_scene()});
  ASSERT_EQ(tables.size(), 4u);
  EXPECT_EQ(tables[0].title, "Necks");
  ASSERT_EQ(tables[0].rows.size(), 1u);
  EXPECT_EQ(tables[0].rows[0],
            (std::vector<std::string>{"toy", "1234", "500", "2", "0.012", "0.005", "12.5", "300.3",
                                      "5.25", "0.1", "caged", "Theorem 2 (reach)", "-"}));
  EXPECT_EQ(tables[1].title, "Double forks");
  EXPECT_EQ(tables[1].rows.at(0),
            (std::vector<std::string>{"toy", "77", "500", "1", "0.03", "0.375", "410", "4.25",
                                      "undecided", "-", "-"}));
  EXPECT_EQ(tables[2].title, "Cage synthesis");
  ASSERT_EQ(tables[2].rows.size(), 2u);
  // Results without hand names (written before hands were compared): "-", and no gripper x object
  // table.
  EXPECT_EQ(tables[2].rows[0],
            (std::vector<std::string>{"toy", "region", "-", "2", "neck", "2", "0.5", "28", "103.5",
                                      "caged", "Theorem 2 (reach) with Corollary 1 (gap reach)",
                                      "0.0025", "0.0011", "0.004", "0.75", "-"}));
  EXPECT_EQ(tables[2].rows[1],
            (std::vector<std::string>{"toy", "loop", "-", "1", "none", "1", "0", "702", "-",
                                      "not caged (1 of 1 seeds stopped at the time limit)", "-",
                                      "-", "-", "-", "-",
                                      "gap epsilon' # not below epsilon # (650 of 702 attempts)"}));
  EXPECT_EQ(tables[3].title, "Escape trials");
  EXPECT_EQ(tables[3].rows.at(0),
            (std::vector<std::string>{"toy", "certified cage", "0/8", "1/2", "1", "0.125", "8/8",
                                      "2/2", "130.3", "2500"}));
}

// The gripper x object table: rows the objects, columns the hands in order of first appearance,
// each cell the first method that caged (else the first method) with its attempts, or why not.
TEST(StageResults, TheGripperObjectTableCellsAreWhatTheMethodsSay) {
  SceneResult a = full_scene();  // region caged (2 hands), loop not caged (no candidate)
  a.synthesis->methods[0].gripper = "pr2";
  a.synthesis->methods[1].gripper = "pr2";
  a.synthesis->methods[1].hands = 2;
  SynthesisMethodResult jaw_loop = uncaged_method();  // failed, then caged by region
  jaw_loop.gripper = "parallel_jaw";
  jaw_loop.candidates = 2;
  SynthesisMethodResult jaw_region = caged_method();
  jaw_region.gripper = "parallel_jaw";
  jaw_region.hands = 1;
  a.synthesis->methods.push_back(jaw_loop);
  a.synthesis->methods.push_back(jaw_region);
  SceneResult b = full_scene();
  b.scene = "thick";
  SynthesisMethodResult ruled = uncaged_method();
  ruled.gripper = "three_finger";
  ruled.candidates = 1;
  ruled.attempts = 0;
  ruled.ruled_out = true;
  ruled.failure_reason = "neck epsilon 80 mm: no window of the hand holds a point 80 mm clear";
  SynthesisMethodResult failed = uncaged_method();
  failed.gripper = "parallel_jaw";
  failed.candidates = 3;
  b.synthesis->methods = {ruled, failed};
  expect_round_trip(ruled, synthesis_method_from_json);

  const GripperObjectTable t = gripper_object_table({a, b});
  EXPECT_EQ(t.grippers,
            (std::vector<std::string>{"pr2 (2 hands)", "parallel_jaw", "three_finger"}));
  const Table table = to_table(t);
  EXPECT_EQ(table.title, "Gripper x object");
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0],
            (std::vector<std::string>{"toy", "certified 1 of 2 seeds (region, 28 attempts)",
                                      "certified 1 of 2 seeds (region, 28 attempts)", "-"}));
  EXPECT_EQ(
      table.rows[1],
      (std::vector<std::string>{
          "thick", "-", "failed (loop): gap epsilon' # not below epsilon # (650 of 702 attempts)",
          "ruled out: neck epsilon 80 mm: no window of the hand holds a point 80 mm clear"}));
  const json j = to_json(t);
  EXPECT_EQ(j["objects"][1]["cells"][0]["gripper"], "parallel_jaw");
  EXPECT_EQ(j["objects"][1]["cells"][0]["outcome"], "failed");
  EXPECT_EQ(j["objects"][1]["cells"][0]["attempts"], 702);
  EXPECT_EQ(j["objects"][1]["cells"][1]["outcome"], "ruled out");
  // Between the synthesis and the escape tables.
  const std::vector<Table> tables = suite_tables({a, b});
  ASSERT_EQ(tables.size(), 5u);
  EXPECT_EQ(tables[3].title, "Gripper x object");
  EXPECT_EQ(tables[3].rows, table.rows);
}

TEST(StageResults, TablesLeaveOutWhatAStageDidNotGive) {
  SceneResult s = full_scene();
  s.features->forks.reset();
  s.features->necks->necks.clear();
  s.loops.reset();
  s.synthesis.reset();
  EscapeStageResult& e = *s.escape;
  e.configuration = "none";
  e.rigid = e.deformable = e.control_rigid = e.control_deformable = std::nullopt;
  const std::vector<Table> tables = suite_tables({s});
  ASSERT_EQ(tables.size(), 2u);  // no double fork, no synthesis rows
  EXPECT_EQ(tables[0].rows.at(0),
            (std::vector<std::string>{"toy", "1234", "500", "0", "-", "-", "12.5", "300.3", "-",
                                      "-", "-", "-", "-"}));
  EXPECT_EQ(tables[1].rows.at(0),
            (std::vector<std::string>{"toy", "none", "-", "-", "-", "-", "-", "-", "-", "-"}));
}

TEST(StageResults, TheIntakeColumnSaysHowEachObjectCameIn) {
  const std::vector<IntakeStageResult> kinds = intakes();
  std::vector<SceneResult> scenes;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    SceneResult s = full_scene();
    s.scene = "toy" + std::to_string(i);
    s.intake = kinds[i];
    if (kinds[i].refused) {  // no stage ran
      SceneResult bare;
      bare.scene = s.scene;
      bare.complete = true;
      bare.intake = kinds[i];
      s = bare;
    }
    scenes.push_back(s);
  }
  const std::vector<Table> tables = suite_tables(scenes);
  ASSERT_EQ(tables[0].title, "Necks");
  ASSERT_EQ(tables[0].rows.size(), 4u);
  EXPECT_EQ(tables[0].columns.back(), "intake");
  EXPECT_EQ(tables[0].rows[0].back(), "as is");
  EXPECT_EQ(tables[0].rows[1].back(),
            "repaired (merged 12 duplicate vertices; closed 1 hole; Hausdorff 0.42 mm, 0.21%)");
  EXPECT_EQ(tables[0].rows[2].back(), "reconstructed (25000 points; farthest point 1.5 mm, 0.75%)");
  // The refused object has a row of its own in the necks table: its name and the reason.
  std::vector<std::string> refused_row(tables[0].columns.size(), "-");
  refused_row.front() = "toy3";
  refused_row.back() = "refused (" + *kinds[3].refused + ")";
  EXPECT_EQ(tables[0].rows[3], refused_row);
  // The other columns are those of a scene without the intake.
  std::vector<std::string> row = tables[0].rows[0];
  row.back() = "-";
  row.front() = "toy";
  EXPECT_EQ(row, suite_tables({full_scene()})[0].rows[0]);
  ASSERT_EQ(tables[1].title, "Double forks");
  EXPECT_EQ(tables[1].rows.size(), 3u);  // no row for the refused object
  EXPECT_EQ(tables[1].rows[1].back(),
            "repaired (merged 12 duplicate vertices; closed 1 hole; Hausdorff 0.42 mm, 0.21%)");
  // A step is named by its words before its first parenthesis.
  SceneResult one = scenes[1];
  one.intake->report.steps = {"filled 1 hole (the widest 3 mm across)"};
  EXPECT_EQ(suite_tables({one})[0].rows[0].back(),
            "repaired (filled 1 hole; Hausdorff 0.42 mm, 0.21%)");
  // The JSON keys.
  const json refused = to_json(kinds[3]);
  EXPECT_EQ(refused, json({{"kind", "refused"}, {"reason", *kinds[3].refused}}));
  const json repaired = to_json(kinds[1]);
  EXPECT_EQ(repaired["kind"], "repaired");
  EXPECT_EQ(repaired["hausdorff"], 0.00042);
  EXPECT_EQ(repaired["hausdorff_relative"], 0.0021);
  EXPECT_EQ(repaired["steps"].size(), 2u);
  EXPECT_FALSE(repaired.contains("points"));
  EXPECT_EQ(to_json(kinds[2])["points"], 25000);
}

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cagebench::testing::fresh_temp_dir("stage_results");
    fs::create_directories(dir_ + "/scenes");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_scene(const json& scene) {
    const std::string path = dir_ + "/scenes/" + scene["scene"].get<std::string>() + ".json";
    write_file_atomic(path, scene.dump(2) + "\n");
    return path;
  }

  // The message of the InputError write_suite_tables throws, "" for none.
  std::string table_error() {
    try {
      write_suite_tables({dir_}, dir_ + "/out");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::string dir_;
};

TEST_F(SceneFiles, TablesAndResultsComeFromTheFiles) {
  json scene = to_json(full_scene());
  scene["run_key"] = {{"hash", "abc"}};
  scene["loops"]["loops"][0]["certificate"]["reasons"] = {"a detail the tables do not read"};
  write_scene(scene);
  EXPECT_EQ(write_suite_tables({dir_}, dir_ + "/out"), 1u);
  EXPECT_EQ(read_file(dir_ + "/out/escape_trials.csv"),
            "model,configuration,rigid escapes,deformable escapes,deformed trials,max strain,"
            "control rigid escapes,control deformable escapes,rigid trial ms,deformable trial ms\n"
            "toy,certified cage,0/8,1/2,1,0.125,8/8,2/2,130.3,2500\n");
  const json results = read_json_file(dir_ + "/out/results.json");
  EXPECT_EQ(results["suite"], "demo");
  ASSERT_EQ(results["scenes"].size(), 1u);
  EXPECT_EQ(results["scenes"][0], scene);  // the file as it is, details included
}

TEST_F(SceneFiles, AMissingFieldTheTablesNeedNamesTheFileAndTheField) {
  json scene = to_json(full_scene());
  scene["features"]["timing_ms"].erase("necks");
  const std::string path = write_scene(scene);
  EXPECT_EQ(table_error(), path + ": features.timing_ms.necks: missing");

  scene = to_json(full_scene());
  scene["loops"]["loops"][1]["certificate"].erase("verdict");
  write_scene(scene);
  EXPECT_EQ(table_error(), path + ": loops.loops[1].certificate.verdict: missing");

  scene = to_json(full_scene());
  scene["synthesis"]["methods"][0].erase("certificate");  // caged: the table shows it
  write_scene(scene);
  EXPECT_EQ(table_error(), path + ": synthesis.methods[0].certificate: missing");

  scene = to_json(full_scene());
  scene["escape"]["deformable"].erase("trial_ms");
  write_scene(scene);
  EXPECT_EQ(table_error(), path + ": escape.deformable.trial_ms: missing");

  scene = to_json(full_scene());
  scene["features"]["necks"][1].erase("d");
  write_scene(scene);
  EXPECT_EQ(table_error(), path + ": features.necks[1].d: missing");
}

TEST_F(SceneFiles, AWrongNameOrTypeNamesTheFileAndTheField) {
  json scene = to_json(full_scene());
  scene["loops"]["loops"][0]["kind"] = "handle";
  const std::string path = write_scene(scene);
  EXPECT_EQ(table_error(),
            path + ": loops.loops[0].kind: expected one of \"neck\", \"fork\" (got \"handle\")");

  scene = to_json(full_scene());
  scene["synthesis"]["methods"][0]["certificate"]["theorem"] = "Theorem 3";
  write_scene(scene);
  const std::string theorem_error = table_error();
  EXPECT_EQ(theorem_error.rfind(path + ": synthesis.methods[0].certificate.theorem: ", 0), 0u)
      << theorem_error;
  EXPECT_NE(theorem_error.find("Theorem 3"), std::string::npos) << theorem_error;

  scene = to_json(full_scene());
  scene["escape"]["rigid"]["escapes"] = "none";
  write_scene(scene);
  EXPECT_EQ(table_error(),
            path + ": escape.rigid.escapes: expected an integer in [0, 2147483647], got \"none\"");

  scene = to_json(full_scene());
  scene["escape"]["rigid"]["escapes"] = 9223372036854775808ull;
  write_scene(scene);
  EXPECT_EQ(table_error(), path +
                               ": escape.rigid.escapes: expected an integer in [0, 2147483647], "
                               "got 9223372036854775808");

  scene = to_json(full_scene());
  scene["escape"]["rigid"]["escapes"] = -2;
  write_scene(scene);
  EXPECT_EQ(table_error(),
            path + ": escape.rigid.escapes: expected an integer in [0, 2147483647], got -2");
}

TEST_F(SceneFiles, ARefusedObjectIsListedInTablesMd) {
  SceneResult refused;
  refused.scene = "lid";
  refused.suite = "demo";
  refused.complete = true;
  refused.intake = intakes()[3];
  write_scene(to_json(refused));
  write_scene(to_json(full_scene()));
  EXPECT_EQ(write_suite_tables({dir_}, dir_ + "/out"), 2u);
  const std::string tables = read_file(dir_ + "/out/tables.md");
  EXPECT_NE(tables.find("### Refused objects\n\n- lid: " + *refused.intake->refused + "\n"),
            std::string::npos)
      << tables;
  const std::string necks = read_file(dir_ + "/out/necks.csv");
  EXPECT_NE(
      necks.find("\nlid,-,-,-,-,-,-,-,-,-,-,-,\"refused (" + *refused.intake->refused + ")\"\n"),
      std::string::npos)
      << necks;
  // A wrong intake kind names the file and the field.
  json bad = to_json(refused);
  bad["intake"]["kind"] = "guessed";
  const std::string path = write_scene(bad);
  EXPECT_EQ(table_error().rfind(path + ": intake.kind: expected one of \"as is\"", 0), 0u);
}

TEST_F(SceneFiles, AnIncompleteFileIsSkipped) {
  write_scene({{"scene", "half"}, {"complete", false}});
  json scene = to_json(full_scene());
  write_scene(scene);
  EXPECT_EQ(write_suite_tables({dir_}, dir_ + "/out"), 1u);
}

// One printable line on stderr that starts with "cagebench: FILE: ".
void expect_one_line_naming(const testing::CliResult& r, const std::string& file) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_EQ(r.err.rfind("cagebench: " + file + ": ", 0), 0u) << r.err;
  for (unsigned char c : r.err.substr(0, r.err.size() - 1))
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << r.err;
}

// Results files of the wrong shape, given as either side of `table --compare`: exit 2 with one
// line naming the file, whatever is missing or of the wrong type (no lookup of a missing key).
TEST(StageResults, CompareRefusesResultsFilesOfTheWrongShape) {
  const std::string dir = testing::fresh_temp_dir("compare_results");
  const std::string good = dir + "/good";
  fs::create_directories(good);
  write_file_atomic(good + "/results.json",
                    R"({"scenes": [{"scene": "a", "loops": {"verdict": "caged", "t_ms": 1}}]})");
  const std::vector<std::string> bad_files = {"{}",
                                              "[]",
                                              "",
                                              R"({"scenes": [{"scene": "a", "loo)",
                                              R"({"scenes": 5})",
                                              R"({"scenes": [{"scene": 1}]})",
                                              R"({"scenes": [{}]})",
                                              R"({"scenes": [5]})"};
  for (std::size_t i = 0; i < bad_files.size(); ++i) {
    const std::string bad = dir + "/bad" + std::to_string(i);
    fs::create_directories(bad);
    write_file_atomic(bad + "/results.json", bad_files[i]);
    SCOPED_TRACE(bad_files[i]);
    expect_one_line_naming(testing::run_cagebench("table --compare " + bad + " " + good),
                           bad + "/results.json");
    expect_one_line_naming(testing::run_cagebench("table --compare " + good + " " + bad),
                           bad + "/results.json");
  }
  const auto same = testing::run_cagebench("table --compare " + good + " " + good);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  fs::remove_all(dir);
}

// `table --agreement` over the committed suites' results: no certified cage of any suite let the
// planner out, and the table is written with --out; folders without planner results: exit 2.
TEST(StageResults, AgreementOverTheCommittedSuitesFindsNoEscapeFromACertifiedCage) {
  const std::string results = std::string(CAGEBENCH_SOURCE_DIR) + "/results";
  const std::string dir = testing::fresh_temp_dir("agreement");
  const auto r = testing::run_cagebench("table --agreement " + results + "/default " + results +
                                        "/paper " + results + "/wild --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir + "/agreement.csv");
  int certified_rows = 0;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(",certified cages,") == std::string::npos) continue;
    ++certified_rows;
    // suite, group, count, with an escape found, ...
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_GE(cells.size(), 6u) << line;
    EXPECT_EQ(cells[3], "0") << line;
    EXPECT_EQ(cells[5].substr(0, 2), "0/") << line;
  }
  EXPECT_EQ(certified_rows, 4) << csv;  // default, paper, wild and all
  fs::create_directories(dir + "/empty/scenes");
  expect_one_line_naming(testing::run_cagebench("table --agreement " + dir + "/empty"),
                         dir + "/empty");
  fs::remove_all(dir);
}

// Neck files of the wrong shape given to `verify --neck` and `escape --neck`: exit 2, one line.
TEST(StageResults, VerifyAndEscapeRefuseNeckFilesOfTheWrongShape) {
  const std::string dir = testing::fresh_temp_dir("neck_files");
  const std::string cube = dir + "/cube.off", loop = dir + "/loop.json";
  write_file_atomic(cube,
                    "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
                    "3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n"
                    "3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n");
  write_file_atomic(loop, R"({"tools": [[[0, 0, 0], [1, 0, 0]]]})");
  write_file_atomic(dir + "/boxes.json", R"([{"center": [3, 3, 3], "half_extents": [1, 1, 1]}])");
  const std::vector<std::string> bad_necks = {R"({"necks": [{}]})", R"({"necks": [5]})",
                                              R"({"necks": 5})", "[]", "{}"};
  for (std::size_t i = 0; i < bad_necks.size(); ++i) {
    const std::string neck = dir + "/neck" + std::to_string(i) + ".json";
    write_file_atomic(neck, bad_necks[i]);
    SCOPED_TRACE(bad_necks[i]);
    expect_one_line_naming(
        testing::run_cagebench("verify --mesh " + cube + " --loop " + loop + " --neck " + neck),
        neck);
    expect_one_line_naming(testing::run_cagebench("escape " + cube + " --boxes " + dir +
                                                  "/boxes.json --loop " + loop + " --neck " + neck),
                           neck);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cagebench::cli

namespace cagebench::cli {
namespace {

TEST(StageResults, PlannerTablesPutThePlannerNextToTheTrials) {
  SceneResult s = full_scene();
  PlannerStageResult p;
  p.planner = "rrtconnect";
  p.configurations.push_back({"certified cage", Verdict::kCaged, 20, 0, 0, 0, 10, 0, ""});
  p.configurations.push_back({"opened control", std::nullopt, 20, 19, 0, 0.25, 10, 1000000, ""});
  p.configurations.push_back({"attempt 3", Verdict::kUndecided, 4, 1, 0, 1.5, 2, 0, ""});
  p.configurations.push_back(
      {"attempt 9", Verdict::kUndecided, 0, 0, 0, 0, 2, 0, "start collides"});
  s.planner = p;
  // The JSON reads back to the same JSON.
  const json j = to_json(p);
  EXPECT_EQ(to_json(planner_stage_from_json(JsonField(j, "x.json"))), j);
  const std::vector<Table> tables = suite_tables({s});
  ASSERT_EQ(tables.size(), 6u);
  EXPECT_EQ(tables[4].title, "Escape planning");
  ASSERT_EQ(tables[4].rows.size(), 4u);
  EXPECT_EQ(tables[4].rows[1], (std::vector<std::string>{"toy", "opened control", "opened", "20",
                                                         "19", "0", "0.25", "10", "1000000"}));
  EXPECT_EQ(tables[4].rows[3][3], "refused");
  EXPECT_EQ(tables[5].title, "Planner and trials");
  ASSERT_EQ(tables[5].rows.size(), 3u);
  // The certified cage against the escape stage's rigid trials (0/8), the control against the
  // control's (8/8); the refused attempt is not counted.
  EXPECT_EQ(tables[5].rows[0],
            (std::vector<std::string>{"certified cages", "1", "0", "0/20", "0/8"}));
  EXPECT_EQ(tables[5].rows[1],
            (std::vector<std::string>{"opened controls", "1", "1", "19/20", "8/8"}));
  EXPECT_EQ(tables[5].rows[2],
            (std::vector<std::string>{"undecided configurations", "1", "1", "1/4", "-"}));
}

// Two suites: rows per suite and group, then the sums over both; a suite without an undecided
// configuration has no such row; the share escaping is escaping configurations / configurations.
TEST(StageResults, AgreementTableSumsThePlannerOverSuites) {
  SceneResult a = full_scene();
  PlannerStageResult p;
  p.planner = "rrtconnect";
  p.configurations.push_back({"certified cage", Verdict::kCaged, 20, 0, 0, 0, 10, 0, ""});
  p.configurations.push_back({"opened control", std::nullopt, 20, 19, 0, 0.25, 10, 0, ""});
  p.configurations.push_back({"attempt 3", Verdict::kUndecided, 4, 1, 0, 1.5, 2, 0, ""});
  p.configurations.push_back({"attempt 5", Verdict::kUndecided, 4, 0, 0, 0, 2, 0, ""});
  a.planner = p;
  SceneResult b = full_scene();
  b.escape.reset();
  PlannerStageResult q;
  q.planner = "rrtconnect";
  q.configurations.push_back({"loop around neck 0", Verdict::kCaged, 20, 0, 0, 0, 10, 0, ""});
  q.configurations.push_back({"opened loop around neck 0", std::nullopt, 4, 3, 0, 0.1, 10, 0, ""});
  b.planner = q;
  const Table t = agreement_table({{"one", {a}}, {"two", {b}}});
  EXPECT_EQ(t.title, "Planner agreement");
  ASSERT_EQ(t.rows.size(), 3u + 2u + 3u);
  EXPECT_EQ(t.rows[0],
            (std::vector<std::string>{"one", "certified cages", "1", "0", "0", "0/20", "0/8"}));
  EXPECT_EQ(t.rows[2], (std::vector<std::string>{"one", "undecided configurations", "2", "1", "0.5",
                                                 "1/8", "-"}));
  // The second suite ran no Bullet trials.
  EXPECT_EQ(t.rows[4],
            (std::vector<std::string>{"two", "opened controls", "1", "1", "1", "3/4", "-"}));
  EXPECT_EQ(t.rows[5],
            (std::vector<std::string>{"all", "certified cages", "2", "0", "0", "0/40", "0/8"}));
  EXPECT_EQ(t.rows[6],
            (std::vector<std::string>{"all", "opened controls", "2", "2", "1", "22/24", "8/8"}));
}

}  // namespace
}  // namespace cagebench::cli
