#include "cagebench/bench/names.hpp"

#include "cagebench/base/error.hpp"

namespace cagebench {

std::string to_string(FeatureKind kind) {
  return kind == FeatureKind::kNeck ? "neck" : "double fork";
}

std::string short_name(FeatureKind kind) {
  return kind == FeatureKind::kNeck ? "neck" : "fork";
}

const std::vector<std::string>& feature_kind_names() {
  static const std::vector<std::string> names{to_string(FeatureKind::kNeck),
                                              to_string(FeatureKind::kDoubleFork)};
  return names;
}

FeatureKind feature_kind_from_string(const std::string& name) {
  for (FeatureKind kind : {FeatureKind::kNeck, FeatureKind::kDoubleFork})
    if (name == to_string(kind)) return kind;
  throw InputError("feature kind must be neck or double fork, not " + name);
}

const std::vector<std::string>& feature_kind_short_names() {
  static const std::vector<std::string> names{short_name(FeatureKind::kNeck),
                                              short_name(FeatureKind::kDoubleFork)};
  return names;
}

FeatureKind feature_kind_from_short_name(const std::string& name) {
  for (FeatureKind kind : {FeatureKind::kNeck, FeatureKind::kDoubleFork})
    if (name == short_name(kind)) return kind;
  throw InputError("loop kind must be neck or fork, not " + name);
}

std::string to_string(Verdict verdict) {
  return verdict == Verdict::kCaged ? "caged" : "undecided";
}

const std::vector<std::string>& verdict_names() {
  static const std::vector<std::string> names{to_string(Verdict::kCaged),
                                              to_string(Verdict::kUndecided)};
  return names;
}

Verdict verdict_from_string(const std::string& name) {
  for (Verdict verdict : {Verdict::kCaged, Verdict::kUndecided})
    if (name == to_string(verdict)) return verdict;
  throw InputError("verdict must be caged or undecided, not " + name);
}

std::string to_string(EndBlock block) {
  switch (block) {
    case EndBlock::kBall:
      return "ball";
    case EndBlock::kDisc:
      return "disc";
    case EndBlock::kNone:
      break;
  }
  return "none";
}

std::string to_string(const Theorem& theorem) {
  std::string name;
  switch (theorem.kind) {
    case TheoremKind::kNone:
      return "";
    case TheoremKind::kTheorem1:
      name = "Theorem 1";
      break;
    case TheoremKind::kTheorem2:
      name = "Theorem 2";
      break;
    case TheoremKind::kProposition2:
      name = "Proposition 2";
      break;
    case TheoremKind::kCorollary1:
      name = "Corollary 1";
      break;
    case TheoremKind::kHandleLinking:
      name = "Handle linking";
      break;
  }
  if (theorem.reach) name += " (reach)";
  if (theorem.disc) name += " (disc)";
  if (theorem.corollary_1) name += " with Corollary 1";
  if (theorem.gap_reach) name += " (gap reach)";
  return name;
}

Theorem theorem_from_string(const std::string& name) {
  Theorem theorem;
  if (name.empty()) return theorem;
  const auto bad = [&name] {
    return InputError(
        "theorem must be named as a certificate names it (e.g. \"Theorem 2 (reach)\"), not \"" +
        name + "\"");
  };
  // The kind's name (none is the start of another), then the qualifiers in to_string's order.
  std::string rest;
  for (TheoremKind kind :
       {TheoremKind::kTheorem1, TheoremKind::kTheorem2, TheoremKind::kProposition2,
        TheoremKind::kCorollary1, TheoremKind::kHandleLinking}) {
    Theorem plain;
    plain.kind = kind;
    const std::string kind_name = to_string(plain);
    if (name.compare(0, kind_name.size(), kind_name) == 0) {
      theorem.kind = kind;
      rest = name.substr(kind_name.size());
    }
  }
  if (theorem.kind == TheoremKind::kNone) throw bad();
  const auto take = [&rest](const std::string& qualifier) {
    if (rest.compare(0, qualifier.size(), qualifier) != 0) return false;
    rest.erase(0, qualifier.size());
    return true;
  };
  theorem.reach = take(" (reach)");
  theorem.disc = take(" (disc)");
  theorem.corollary_1 = take(" with Corollary 1");
  theorem.gap_reach = take(" (gap reach)");
  if (!rest.empty()) throw bad();
  return theorem;
}

std::string to_string(FeaturePath path) {
  return path == FeaturePath::kP ? "p" : "p_prime";
}

std::string to_string(AugmentationMethod method) {
  switch (method) {
    case AugmentationMethod::kScaledHull:
      return "scaled hull";
    case AugmentationMethod::kRadial:
      return "radial";
    case AugmentationMethod::kNone:
      break;
  }
  return "";
}

std::string to_string(SynthesisMethod method) {
  switch (method) {
    case SynthesisMethod::kRegion:
      return "region";
    case SynthesisMethod::kLoop:
      return "loop";
    case SynthesisMethod::kRefine:
      return "refine";
  }
  return "unknown";
}

const std::vector<std::string>& synthesis_method_names() {
  static const std::vector<std::string> names{to_string(SynthesisMethod::kRegion),
                                              to_string(SynthesisMethod::kLoop),
                                              to_string(SynthesisMethod::kRefine)};
  return names;
}

SynthesisMethod synthesis_method_from_string(const std::string& name) {
  for (SynthesisMethod method :
       {SynthesisMethod::kRegion, SynthesisMethod::kLoop, SynthesisMethod::kRefine})
    if (name == to_string(method)) return method;
  throw InputError("synthesis: method must be region, loop or refine, not " + name);
}

std::string to_string(AttemptOutcome outcome) {
  switch (outcome) {
    case AttemptOutcome::kNoFreeStart:
      return "no collision-free start";
    case AttemptOutcome::kNoContact:
      return "no contact on approach";
    case AttemptOutcome::kPenetration:
      return "penetration";
    case AttemptOutcome::kHandsCollide:
      return "hands collide";
    case AttemptOutcome::kNotOpposed:
      return "hands not opposed";
    case AttemptOutcome::kNoCagingLoop:
      return "no caging loop";
    case AttemptOutcome::kNotVerified:
      return "certificate refused";
    case AttemptOutcome::kCaged:
      return "caged";
  }
  return "unknown";
}

std::string to_string(SearchStop stop) {
  switch (stop) {
    case SearchStop::kNone:
      return "none";
    case SearchStop::kAttemptBudget:
      return "attempt budget";
    case SearchStop::kStopCondition:
      return "time limit";
  }
  return "unknown";
}

SearchStop search_stop_from_string(const std::string& name) {
  for (SearchStop s : {SearchStop::kNone, SearchStop::kAttemptBudget, SearchStop::kStopCondition})
    if (to_string(s) == name) return s;
  throw InputError("synthesis: a search stops at the attempt budget, the time limit or none, not " +
                   name);
}

std::string to_string(CageabilityVerdict verdict) {
  switch (verdict) {
    case CageabilityVerdict::kPossible:
      return "possible";
    case CageabilityVerdict::kWindowTooSmall:
      return "window too small";
    case CageabilityVerdict::kGapTooWide:
      return "gap too wide";
    case CageabilityVerdict::kLoopTooWide:
      return "loop too wide";
    case CageabilityVerdict::kNotChecked:
      return "not checked";
  }
  return "unknown";
}

namespace {

constexpr IntakeKind kIntakeKinds[] = {IntakeKind::kAsIs, IntakeKind::kRepaired,
                                       IntakeKind::kReconstructed};

}  // namespace

const std::vector<std::string>& intake_kind_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (IntakeKind kind : kIntakeKinds) n.push_back(intake_kind_name(kind));
    return n;
  }();
  return names;
}

IntakeKind intake_kind_from_string(const std::string& name) {
  for (IntakeKind kind : kIntakeKinds)
    if (name == intake_kind_name(kind)) return kind;
  throw InputError("intake kind must be as is, repaired or reconstructed, not " + name);
}

}  // namespace cagebench
