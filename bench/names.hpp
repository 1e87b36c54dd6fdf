#pragma once
// The names that reports, tables and captions print for the outcome types, and the parsing of
// the names a user writes (command-line options, suite files).

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/sim/certified_synthesis.hpp"

#include <string>
#include <vector>

namespace cagebench {

// "neck" or "double fork".
std::string to_string(FeatureKind kind);

// "neck" or "fork": a surface loop's kind in the loops reports.
std::string short_name(FeatureKind kind);

// The names feature_kind_from_string accepts: "neck", "double fork".
const std::vector<std::string>& feature_kind_names();

// The kind named `name` (as to_string prints it); InputError for any other name.
FeatureKind feature_kind_from_string(const std::string& name);

// The names feature_kind_from_short_name accepts: "neck", "fork".
const std::vector<std::string>& feature_kind_short_names();

// The kind named `name` (as short_name prints it); InputError for any other name.
FeatureKind feature_kind_from_short_name(const std::string& name);

// "caged" or "undecided".
std::string to_string(Verdict verdict);

// The names verdict_from_string accepts: "caged", "undecided".
const std::vector<std::string>& verdict_names();

// The verdict named `name` (as to_string prints it); InputError for any other name.
Verdict verdict_from_string(const std::string& name);

// "ball", "disc" or "none": what keeps a neck's end point out of S(l).
std::string to_string(EndBlock block);

// The theorem with its qualifiers, e.g. "Theorem 2", "Theorem 2 (reach) with Corollary 1 (gap
// reach)", "Proposition 2 (gap reach)"; "" for TheoremKind::kNone.
std::string to_string(const Theorem& theorem);

// The theorem `name` names, with its qualifiers (as to_string prints it; "" is TheoremKind::kNone);
// InputError for any other text.
Theorem theorem_from_string(const std::string& name);

// "p" or "p_prime".
std::string to_string(FeaturePath path);

// "scaled hull", "radial", or "" for kNone.
std::string to_string(AugmentationMethod method);

// "region" or "loop".
std::string to_string(SynthesisMethod method);

// Why a synthesis attempt ended, for messages and JSON ("no collision-free start", "caged", ...).
std::string to_string(AttemptOutcome outcome);
// "attempt budget"; the stop condition, which the program's runs use for their time limit only,
// is "time limit"; "none".
std::string to_string(SearchStop stop);
// The inverse of to_string(SearchStop); InputError for any other name.
SearchStop search_stop_from_string(const std::string& name);

// "possible", "window too small", "gap too wide", "not checked".
std::string to_string(CageabilityVerdict verdict);

// The names synthesis_method_from_string accepts: "region", "loop", "refine".
const std::vector<std::string>& synthesis_method_names();

// The method named `name` (as to_string prints it); InputError for any other name.
SynthesisMethod synthesis_method_from_string(const std::string& name);

// The names intake_kind_from_string accepts: intake_kind_name of each kind ("as is", "repaired",
// "reconstructed").
const std::vector<std::string>& intake_kind_names();

// The kind named `name` (as intake_kind_name prints it); InputError for any other name.
IntakeKind intake_kind_from_string(const std::string& name);

}  // namespace cagebench
