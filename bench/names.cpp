#include "cagebench/bench/names.hpp"

#include "cagebench/base/error.hpp"

namespace cagebench {

std::string to_string(FeatureKind kind) {
  return kind == FeatureKind::kNeck ? "neck" : "double fork";
}

std::string short_name(FeatureKind kind) {
  return kind == FeatureKind::kNeck ? "neck" : "fork";
}

std::string to_string(Verdict verdict) {
  return verdict == Verdict::kCaged ? "caged" : "undecided";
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
  }
  if (theorem.reach) name += " (reach)";
  if (theorem.corollary_1) name += " with Corollary 1";
  if (theorem.gap_reach) name += " (gap reach)";
  return name;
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
  return method == SynthesisMethod::kRegion ? "region" : "loop";
}

const std::vector<std::string>& synthesis_method_names() {
  static const std::vector<std::string> names{to_string(SynthesisMethod::kRegion),
                                              to_string(SynthesisMethod::kLoop)};
  return names;
}

SynthesisMethod synthesis_method_from_string(const std::string& name) {
  for (SynthesisMethod method : {SynthesisMethod::kRegion, SynthesisMethod::kLoop})
    if (name == to_string(method)) return method;
  throw InputError("synthesis: method must be region or loop, not " + name);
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
    case AttemptOutcome::kNotVerified:
      return "certificate refused";
    case AttemptOutcome::kCaged:
      return "caged";
  }
  return "unknown";
}

}  // namespace cagebench
