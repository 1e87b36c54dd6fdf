#pragma once
// What each stage of a suite hands the tables, typed: the part of a scene's result file
// (scenes/NAME.json, keys in docs/cli.md) that the tables read. Each struct is written by its
// to_json and read back by its *_from_json here, so that every key the tables read is named once.
// The stages write more beside these keys (poses, whole certificates, escape reports with every
// trial); those details are not read back.

#include "cagebench/base/json_read.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/sim/certified_synthesis.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cagebench::cli {

// The numbers of a certificate the tables show; its JSON holds the keys of the certificate's own
// JSON (to_json(const Certificate&)) with the same values.
struct CertificateSummary {
  Verdict verdict = Verdict::kUndecided;
  Theorem theorem;
  double gap = 0;
  double gap_reach = 0;
  double epsilon = 0;
};

// The summary of `certificate`.
CertificateSummary certificate_summary(const Certificate& certificate);

// The features stage's necks: the necks found, the tet mesh's size, the threshold d applied and
// the timings (medians).
struct NeckStageResult {
  std::vector<Neck> necks;
  std::size_t tet_vertices = 0;
  double min_d = 0;
  double tetrahedralisation_ms = 0;
  double necks_ms = 0;  // distance field and filtration
};

// The features stage's double forks: the forks found, the skeleton's size and the timings.
struct ForkStageResult {
  std::vector<DoubleFork> forks;
  std::size_t skeleton_vertices = 0;
  double skeleton_ms = 0;
  double forks_ms = 0;  // the search on the skeleton
};

// The features stage's handles (find_handles, features/handles.hpp): the genus, the kept loops of
// the basis by kind, the spurious ones left out, the interior loops checked inside (the handle
// candidates of synthesis), and the timing (median).
struct HandleStageResult {
  int genus = 0;
  std::size_t handle_loops = 0, tunnel_loops = 0, mixed_loops = 0;
  std::size_t spurious_loops = 0;
  double min_tunnel_size = 0;
  std::size_t interior_inside = 0;      // interior loops checked inside
  std::optional<double> clearance;      // the least clearance of those (none when none)
  std::optional<double> shortest_loop;  // the shortest kept loop's length (none when none)
  double handles_ms = 0;
};

// The handle summary of an analysis (timing not set).
HandleStageResult handle_stage_result(const HandleAnalysis& analysis);

// The "features" object of a scene result.
struct FeaturesStageResult {
  std::size_t surface_vertices = 0;
  std::size_t surface_faces = 0;
  std::optional<NeckStageResult> necks;      // when necks were searched
  std::optional<ForkStageResult> forks;      // when double forks were searched
  std::optional<HandleStageResult> handles;  // when handles were searched
};

// One surface loop of the loops stage, grown around the feature_index-th neck or fork.
struct LoopStageEntry {
  FeatureKind kind = FeatureKind::kNeck;
  std::size_t feature_index = 0;
  bool found = false;  // a loop that verifies was found
  double length = 0;   // metres
  std::size_t candidates = 0;
  CertificateSummary certificate;
  double timing_ms = 0;      // loop construction (median)
  std::string reason;        // why no loop verified; written only when not found
  std::optional<Loop> loop;  // the verified loop, else the best candidate; none without one
};

// The "loops" object of a scene result: necks' loops first, then forks'.
struct LoopsStageResult {
  std::vector<LoopStageEntry> loops;
};

// One seed's synthesis run of a method.
struct SynthesisSeedResult {
  std::uint64_t seed = 0;
  bool caged = false;
  std::size_t attempts = 0;
  double timing_ms = 0;                 // median over the repeats
  Theorem theorem;                      // of the certified cage; written only when caged
  SearchStop stop = SearchStop::kNone;  // what ended the search early; written only when one did
};

// One synthesis method over the suite's seeds: the table's row.
struct SynthesisMethodResult {
  SynthesisMethod method = SynthesisMethod::kRegion;
  std::string gripper;  // the hand tried (scene_gripper_label); empty in results without it
  int hands = 1;
  std::size_t candidates = 0;  // candidate features
  std::vector<SynthesisSeedResult> seeds;
  int caged_seeds = 0;
  double success_rate = 0;                 // caged_seeds / seeds
  std::int64_t attempts = 0;               // median over the seeds
  std::optional<double> time_per_cage_ms;  // median over the caged seeds; none when none caged
  // The run shown (the first caged seed, else the first seed): its feature (none without
  // candidates), seed, outcome, and when caged its certificate and penetration.
  std::optional<FeatureKind> feature;
  bool handle = false;  // that feature is a handle (then `feature` is unset)
  std::uint64_t seed = 0;
  bool caged = false;
  std::optional<CertificateSummary> certificate;  // exactly when caged
  std::optional<double> penetration_mm;           // exactly when caged
  // Why the shown run's attempts failed, when not caged (main_failure_reason); empty when caged
  // or no attempt was made.
  std::string failure_reason;
  // The shown run made no attempt: the cageability check ruled every candidate out.
  bool ruled_out = false;
};

// The "synthesis" object of a scene result: one entry per method of the suite.
struct SynthesisStageResult {
  std::vector<SynthesisMethodResult> methods;
  bool candidates_from_features = false;  // candidates of the features stage, else detected
  double candidates_ms = 0;
};

// One set of escape trials (rigid or deformable object, grippers closed or opened).
struct EscapeTrialsResult {
  int trials = 0;
  int escapes = 0;
  bool deformable = false;
  double trial_ms = 0;      // wall time per trial
  int deformed_trials = 0;  // deformable only
  double max_strain = 0;    // deformable only
};

// The "escape" object of a scene result.
struct EscapeStageResult {
  SynthesisMethod method = SynthesisMethod::kRegion;  // of the synthesis run tested
  std::uint64_t seed = 0;
  // "certified cage", "last verified attempt", or "none" (no attempt reached the verifier: no
  // trials).
  std::string configuration;
  std::size_t tet_vertices = 0;  // of the object's tet mesh
  double cell_size = 0;
  double tetrahedralisation_ms = 0;
  std::optional<EscapeTrialsResult> rigid;
  std::optional<EscapeTrialsResult> deformable;          // when the suite asks deformable trials
  std::optional<EscapeTrialsResult> control_rigid;       // grippers opened, when asked
  std::optional<EscapeTrialsResult> control_deformable;  // grippers opened, when asked
};

// Planner runs against one configuration of the grippers.
struct PlannerRunsResult {
  // "certified cage", "last verified attempt", "opened control" or "attempt N" (a refused
  // attempt, N its index among the synthesis attempts).
  std::string configuration;
  // The certificate's verdict; none for an opened control (JSON: "opened").
  std::optional<Verdict> verdict;
  int runs = 0;
  int escapes = 0;
  int failed = 0;
  double median_escape_s = 0;    // over the escaped runs; 0 when none escaped
  double time_limit = 0;         // seconds per run
  std::uint64_t max_states = 0;  // collision queries per run; 0: no bound
  std::string refused;           // why no run was made (the start pose collides); empty otherwise
};

// The "planner" object of a scene result.
struct PlannerStageResult {
  std::string planner;
  std::vector<PlannerRunsResult> configurations;
};

// The "images" object of a scene result.
struct ImagesStageResult {
  std::string file;  // relative to the result folder
  bool grippers = false;
};

// The "intake" object of a scene result: how the scene's object came in (bench/scene.hpp,
// scene_object), or why the intake refused it (then no stage ran).
struct IntakeStageResult {
  std::optional<std::string> refused;  // the intake's message, when it refused the object
  // How it came in, when not refused: the kind, format, steps, the deviation in metres (and
  // relative to the input's bounding-box diagonal), the cloud's points when reconstructed.
  IntakeReport report;
};

// One scene's result file: who it is, whether the run finished, its error, and what each stage
// that ran handed on.
struct SceneResult {
  std::string scene;
  std::size_t index = 0;  // in the suite
  std::string file;       // the scene file (empty for an inline scene)
  std::string suite;
  std::uint64_t seed = 0;
  bool complete = false;                    // every stage ran (or one failed): the file is final
  std::optional<std::string> error;         // the message of the stage that failed
  std::optional<IntakeStageResult> intake;  // none in files written before the intake was recorded
  std::optional<FeaturesStageResult> features;
  std::optional<LoopsStageResult> loops;
  std::optional<SynthesisStageResult> synthesis;
  std::optional<EscapeStageResult> escape;
  std::optional<PlannerStageResult> planner;
  std::optional<ImagesStageResult> images;
};

// The JSON of each result; *_from_json reads it back from a field (InputError "FILE: FIELD:
// problem", e.g. "scenes/queen.json: features.timing_ms.necks: missing"), ignoring keys it does
// not know.
nlohmann::json to_json(const CertificateSummary& certificate);
CertificateSummary certificate_summary_from_json(const JsonField& field);

nlohmann::json to_json(const IntakeStageResult& intake);
IntakeStageResult intake_stage_from_json(const JsonField& field);

nlohmann::json to_json(const FeaturesStageResult& features);
FeaturesStageResult features_stage_from_json(const JsonField& field);

nlohmann::json to_json(const LoopStageEntry& entry);
LoopStageEntry loop_stage_entry_from_json(const JsonField& field);

nlohmann::json to_json(const LoopsStageResult& loops);
LoopsStageResult loops_stage_from_json(const JsonField& field);

nlohmann::json to_json(const SynthesisSeedResult& seed);
SynthesisSeedResult synthesis_seed_from_json(const JsonField& field);

nlohmann::json to_json(const SynthesisMethodResult& method);
SynthesisMethodResult synthesis_method_from_json(const JsonField& field);

nlohmann::json to_json(const SynthesisStageResult& synthesis);

nlohmann::json to_json(const PlannerStageResult& planner);
PlannerStageResult planner_stage_from_json(const JsonField& field);
SynthesisStageResult synthesis_stage_from_json(const JsonField& field);

nlohmann::json to_json(const EscapeTrialsResult& trials);
EscapeTrialsResult escape_trials_from_json(const JsonField& field);

nlohmann::json to_json(const EscapeStageResult& escape);
EscapeStageResult escape_stage_from_json(const JsonField& field);

nlohmann::json to_json(const ImagesStageResult& images);
ImagesStageResult images_stage_from_json(const JsonField& field);

// A whole scene result, each stage's object under its stage's name.
nlohmann::json to_json(const SceneResult& scene);
SceneResult scene_result_from_json(const JsonField& field);

// `typed` with the keys of `details` that it lacks added; objects both hold are merged the same
// way, and so are arrays of the same length, element by element; otherwise `typed`'s value is
// kept. A stage writes its typed result's JSON this way with its other numbers around it.
nlohmann::json merge_details(nlohmann::json typed, const nlohmann::json& details);

}  // namespace cagebench::cli
