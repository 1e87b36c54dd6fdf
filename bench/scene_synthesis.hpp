#pragma once
// Certified cage synthesis for a scene, as the `synth` command, the suite's synthesis stage and
// the escape trials run it: the scene's candidate features are detected, then the region-based
// (Algorithms 5, 6) or loop-based (Algorithm 4) method searches a certified configuration for
// the scene's number of hands, each stage timed.

#include "cagebench/bench/scene.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/certified_synthesis.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cagebench {

struct SceneSynthesisOptions {
  SynthesisMethod method = SynthesisMethod::kRegion;
  int hands = 0;                 // 1 or 2; 0: the scene's
  std::int64_t seed = -1;        // negative: the scene's
  int tries_per_edge = 50;       // Algorithm 6
  bool paper_gap = false;        // gaps held to the paper's epsilon' < epsilon
  double time_limit = 10;        // seconds of synthesis (feature detection not counted); the search
                                 // stops at the first attempt after it (SynthesisResult::stop)
  std::size_t max_attempts = 0;  // at most this many attempts (0: no bound); unlike the time
                                 // limit, the same on any machine
};

struct SceneSynthesis {
  std::vector<CagingFeature> features;  // the candidates, in search order
  CertifiedSynthesis synthesis;
  SynthesisMethod method = SynthesisMethod::kRegion;
  int hands = 1;
  std::uint64_t seed = 0;
  double features_ms = 0;        // feature detection
  double synthesis_ms = 0;       // approach, close and certify, every attempt
  double time_limit = 0;         // the options' time limit (s)
  std::size_t max_attempts = 0;  // the options' attempt budget (0: none)
  // The feature caged (when caged), else the first candidate; nullptr when there is none.
  const CagingFeature* feature() const;
};

// The feature search a scene asks for: its necks / forks switches, threshold d and cell size
// (scene_feature_options); forks wider
// than the gripper's closed loop (closed_loop_diameter), since narrower ones cannot be caged.
FeatureSearch scene_feature_search(const Scene& scene, const GripperModel& model);

// Detects the features of `mesh` (the scene's object) and runs the synthesis. InputError for a
// bad hand count.
SceneSynthesis synthesize_scene(const Scene& scene, const SurfaceMesh& mesh,
                                const GripperModel& model, const SceneSynthesisOptions& options);

// The synthesis for a scene whose features are already known (features_ms is left 0). When the
// cageability check (sim/cageability.hpp) rules out every candidate for the hand count, nothing
// is searched: no attempt, synthesis.cageability says why.
SceneSynthesis synthesize_features(const Scene& scene, const SurfaceMesh& mesh,
                                   const GripperModel& model, std::vector<CagingFeature> features,
                                   const SceneSynthesisOptions& options);

// Why the attempts of a synthesis failed, counted: an attempt the verifier refused counts under
// its certificate's first reason with every number replaced by "#" (so that alike refusals
// group), any other failed attempt under its outcome ("no contact", ...). Caged attempts are not
// counted.
std::map<std::string, int> attempt_failure_reasons(const CertifiedSynthesis& s);

// The most frequent of attempt_failure_reasons as "REASON (N of M attempts)"; when no attempt
// was made because the cageability check ruled every feature out, the first feature's
// cageability_reason; empty when nothing failed.
std::string main_failure_reason(const CertifiedSynthesis& s);

// Why the check ruled a feature out, with its figures in millimetres, e.g. "neck epsilon 80 mm:
// no window of the hand holds a point 80 mm clear of its tool curves (at most 50 mm at any finger
// angle)"; empty when it did not.
std::string cageability_reason(const Cageability& c);

// The smallest margin an attempt reached on one failed condition of the certificate (or of the
// synthesis: penetration): `value` against `limit`, which the condition needs `value` below
// (clearance: above).
struct ConditionMargin {
  std::string condition;  // "gap reach", "reach" / "diam(S(l))", "clearance", "penetration"
  double value = 0;
  double limit = 0;
  std::size_t attempt = 0;  // index into the attempts
};

// A feature's failed attempts: how many, grouped by reason (as attempt_failure_reasons), the
// best margin reached on each condition that failed in some attempt, and the time they took.
struct FeatureFailures {
  std::size_t feature = 0;
  int attempts = 0;
  // Summed over its attempts: the time from the previous attempt's end (the synthesis' start,
  // with the cageability check, for the first attempt) to the attempt's end (Attempt::end_ms).
  double time_ms = 0;
  std::map<std::string, int> reasons;
  std::vector<ConditionMargin> best;
};

// Per candidate feature with attempts (in feature order), for a synthesis that caged nothing.
// `max_penetration` is the synthesis' limit (SynthesisOptions).
std::vector<FeatureFailures> feature_failures(const CertifiedSynthesis& s,
                                              double max_penetration = 1e-3);

// One margin for people, in millimetres: "gap reach 4.04 mm, needs below 2.9 mm" (clearance:
// "needs above").
std::string margin_text(const ConditionMargin& m);

// The best margin reached on each failed condition over every feature's failed attempts, as
// "closest: gap reach 4.04 mm, needs below 2.9 mm; reach 12 mm, needs below 9.1 mm"; empty when
// no attempt was measured against any condition (or something was caged).
std::string closest_margins_text(const CertifiedSynthesis& s, double max_penetration = 1e-3);

// {"method", "hands", "seed", "feature", "feature_value", "caged", "poses", "loop" and
// "certificate" (when caged), "attempts" (each with its verdict and reasons when certified),
// "candidates", "stopped" (true when the time limit or the attempt budget ended the search),
// "stopped_by" ("time limit" or "attempt budget", when stopped), "time_limit", "max_attempts",
// "cageability" (per candidate), "failures" (per feature, when not caged),
// "timing_ms": {"features", "synthesis"}}.
nlohmann::json to_json(const GripperModel& model, const SceneSynthesis& s);

}  // namespace cagebench
