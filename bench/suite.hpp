#pragma once
// The suite runner: every scene of a suite through the named stages, in parallel, one result file
// per scene (written atomically, so an interrupted run leaves only complete results), then the
// tables regenerated from the result files.

#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/stage_results.hpp"
#include "cagebench/bench/table.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cagebench::cli {

struct PipelineState;  // bench/pipeline.hpp: what the stages of one scene hand on

// Runs one stage of one scene: reads what earlier stages left in `state` and adds its own object
// under result[stage]. `repeat` runs of the timed work are asked for; timings are medians.
using StageFunction = std::function<void(PipelineState& state, int repeat, nlohmann::json& result)>;

struct SuiteRunOptions {
  std::string out_dir;
  int jobs = 0;         // 0: the core count
  int shard_index = 0;  // run scenes with index % shard_count == shard_index
  int shard_count = 1;
  // Keep complete result files from an earlier run with the same input files (suite, scene and
  // mesh content), stages and repeat count; remove the temporary files a killed run left.
  bool resume = false;
  int repeat = 1;
  bool quiet = false;  // no progress output
};

// What run_suite did with the scenes of its shard.
struct SuiteRunCounts {
  int failed = 0;   // scenes with an error (a stage threw)
  int refused = 0;  // scenes whose object the intake refused (no stage ran)
};

// Runs the suite's scenes (scene i belongs to shard i % N) through its stages, looked up in
// `stages`, and writes out_dir/scenes/NAME.json per scene, then the tables (write_suite_tables). A
// scene whose stage throws gets its error in its result ("error": message) and the run goes on; a
// scene whose object the intake refuses (IntakeRefused) is recorded as refused ("intake":
// {"kind": "refused", "reason": message}) with no stage run, and the run goes on. Before any
// scene runs, throws InputError when a result file would lie outside out_dir or be one of the
// scene's input files. Returns how many scenes failed and how many were refused (reused results
// of --resume not counted).
SuiteRunCounts run_suite(const Suite& suite, const std::map<std::string, StageFunction>& stages,
                         const SuiteRunOptions& options);

// Merges the scene result files under each of `dirs` (shards of one suite; a later directory's
// file for the same scene wins) and writes, into `out_dir`: per table NAME.csv and NAME.md,
// tables.md with all of them, and results.json with every scene's numbers, the gripper x object
// table ("gripper_object", when there are hands to compare), the machine and the
// library versions. A complete scene file is read as a SceneResult (bench/stage_results.hpp):
// InputError "FILE: FIELD: problem" when it lacks a key the tables read. Returns the number of
// scenes merged.
std::size_t write_suite_tables(const std::vector<std::string>& dirs, const std::string& out_dir);

// The suite's tables, one row per scene (the synthesis table one per scene, hand and method),
// scenes in the order given: necks, double forks, cage synthesis, gripper x object, escape
// trials, escape planning, planner and trials; a table without rows
// is left out. Cells with nothing to show (no loop, not caged, trials not run) are "-".
std::vector<Table> suite_tables(const std::vector<SceneResult>& scenes);

// How one hand did on one object (the gripper x object table's cell).
enum class GripperOutcome {
  kCertified,    // some method caged it (certificate `caged`)
  kRuledOut,     // the cageability check ruled every candidate out: nothing searched
  kFailed,       // searched, nothing certified
  kNoCandidate,  // the object has no candidate feature for it
};

std::string to_string(GripperOutcome outcome);  // "certified", "ruled out", ...

// The synthesis results of one hand on one object, over the suite's methods: the first method
// that caged, else the first method.
struct GripperObjectCell {
  GripperOutcome outcome = GripperOutcome::kFailed;
  SynthesisMethod method = SynthesisMethod::kRegion;
  std::int64_t attempts = 0;  // that method's (median over the seeds)
  int caged_seeds = 0;
  int seeds = 0;
  std::string reason;  // when not certified: why (SynthesisMethodResult::failure_reason)
};

struct GripperObjectRow {
  std::string object;                                   // the scene
  std::vector<std::optional<GripperObjectCell>> cells;  // per column; none: not tried
};

// Rows the scenes with synthesis results (in order), columns the hands they name (in order of
// first appearance; "LABEL (2 hands)" for two), from the stored results alone (results without
// hand names are left out). Deterministic: no timings.
struct GripperObjectTable {
  std::vector<std::string> grippers;
  std::vector<GripperObjectRow> rows;
};

GripperObjectTable gripper_object_table(const std::vector<SceneResult>& scenes);

// Table "Gripper x object": a cell "certified (METHOD, N attempts)" (with "K of S seeds" for
// several seeds), "ruled out: REASON", "failed (METHOD): REASON", "no candidate", or "-".
Table to_table(const GripperObjectTable& table);

// {"grippers": [...], "objects": [{"object", "cells": [{"gripper", "outcome", "method",
// "attempts", "caged_seeds", "seeds", "reason" (when not certified)}]}]}: results.json's
// "gripper_object".
nlohmann::json to_json(const GripperObjectTable& table);

// How a planned configuration was judged: certified caged, the opened control of a cage, or
// anything else the planner ran on (a refused synthesis attempt, an unverified loop).
enum class ConfigurationGroup { kCertified, kControl, kUndecided };

std::string to_string(ConfigurationGroup group);  // "certified cages", ...

// Planner runs and Bullet rigid trials on the configurations of one group, summed over scenes.
struct PlannerAgreement {
  ConfigurationGroup group = ConfigurationGroup::kCertified;
  int configurations = 0;
  int escaping = 0;  // configurations with at least one escape found by the planner
  int runs = 0, escapes = 0;
  std::optional<int> trials;  // rigid trials on the same configurations; none when none ran
  int trial_escapes = 0;
};

// The groups that occur among the scenes' planner results (refused configurations left out), in
// the order certified, control, undecided.
std::vector<PlannerAgreement> planner_agreement(const std::vector<SceneResult>& scenes);

// The planner agreement over several suites (name, scenes): a row per suite and group, then, with
// more than one suite, the groups over all of them (a scene in two suites counts in both).
Table agreement_table(const std::vector<std::pair<std::string, std::vector<SceneResult>>>& suites);

// The complete scene results under dir/scenes, in scene order, and the suite's name (empty when
// there are none). InputError when dir has no scenes/ folder or a file lacks a key the tables read.
std::pair<std::string, std::vector<SceneResult>> read_scene_results(const std::string& dir);

// The ratios of every timing and the changes of every verdict between two result folders, as
// readable text.
std::string compare_results(const std::string& old_dir, const std::string& new_dir);

}  // namespace cagebench::cli
