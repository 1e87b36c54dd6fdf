// The printed names of the outcome types, and the parsing of the names users write.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/tests/theorem_fixture.hpp"

#include <gtest/gtest.h>

namespace cagebench {
namespace {

using cagebench::testing::theorem;

TEST(Names, EveryTheoremFormACertificateGives) {
  EXPECT_EQ(to_string(theorem(TheoremKind::kNone)), "");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem1)), "Theorem 1");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2)), "Theorem 2");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2, true)), "Theorem 2 (reach)");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2, false, true)), "Theorem 2 with Corollary 1");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2, false, true, true)),
            "Theorem 2 with Corollary 1 (gap reach)");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2, true, true)),
            "Theorem 2 (reach) with Corollary 1");
  EXPECT_EQ(to_string(theorem(TheoremKind::kTheorem2, true, true, true)),
            "Theorem 2 (reach) with Corollary 1 (gap reach)");
  EXPECT_EQ(to_string(theorem(TheoremKind::kProposition2)), "Proposition 2");
  EXPECT_EQ(to_string(theorem(TheoremKind::kProposition2, false, false, true)),
            "Proposition 2 (gap reach)");
  EXPECT_EQ(to_string(theorem(TheoremKind::kCorollary1)), "Corollary 1");
}

TEST(Names, KindsVerdictsPathsAndAugmentations) {
  EXPECT_EQ(to_string(FeatureKind::kNeck), "neck");
  EXPECT_EQ(to_string(FeatureKind::kDoubleFork), "double fork");
  EXPECT_EQ(short_name(FeatureKind::kNeck), "neck");
  EXPECT_EQ(short_name(FeatureKind::kDoubleFork), "fork");
  EXPECT_EQ(to_string(Verdict::kCaged), "caged");
  EXPECT_EQ(to_string(Verdict::kUndecided), "undecided");
  EXPECT_EQ(to_string(FeaturePath::kP), "p");
  EXPECT_EQ(to_string(FeaturePath::kPPrime), "p_prime");
  EXPECT_EQ(to_string(AugmentationMethod::kScaledHull), "scaled hull");
  EXPECT_EQ(to_string(AugmentationMethod::kRadial), "radial");
  EXPECT_EQ(to_string(AugmentationMethod::kNone), "");
}

TEST(Names, SynthesisMethodsRoundTripAndABadNameIsAnInputError) {
  for (SynthesisMethod method :
       {SynthesisMethod::kRegion, SynthesisMethod::kLoop, SynthesisMethod::kRefine})
    EXPECT_EQ(synthesis_method_from_string(to_string(method)), method);
  EXPECT_EQ(synthesis_method_names(), (std::vector<std::string>{"region", "loop", "refine"}));
  for (const std::string& name : synthesis_method_names())
    EXPECT_EQ(to_string(synthesis_method_from_string(name)), name);
  try {
    synthesis_method_from_string("Region");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "synthesis: method must be region, loop or refine, not Region");
  }
  EXPECT_THROW(synthesis_method_from_string(""), InputError);
}

TEST(Names, KindsVerdictsAndTheoremsReadBackFromTheirNames) {
  for (FeatureKind kind : {FeatureKind::kNeck, FeatureKind::kDoubleFork}) {
    EXPECT_EQ(feature_kind_from_string(to_string(kind)), kind);
    EXPECT_EQ(feature_kind_from_short_name(short_name(kind)), kind);
  }
  EXPECT_EQ(feature_kind_names(), (std::vector<std::string>{"neck", "double fork"}));
  EXPECT_EQ(feature_kind_short_names(), (std::vector<std::string>{"neck", "fork"}));
  for (Verdict verdict : {Verdict::kCaged, Verdict::kUndecided})
    EXPECT_EQ(verdict_from_string(to_string(verdict)), verdict);
  EXPECT_EQ(verdict_names(), (std::vector<std::string>{"caged", "undecided"}));
  EXPECT_EQ(theorem_from_string(""), theorem(TheoremKind::kNone));
  for (TheoremKind kind : {TheoremKind::kTheorem1, TheoremKind::kTheorem2,
                           TheoremKind::kProposition2, TheoremKind::kCorollary1})
    for (int flags = 0; flags < 8; ++flags) {
      const Theorem t = theorem(kind, (flags & 1) != 0, (flags & 2) != 0, (flags & 4) != 0);
      EXPECT_EQ(theorem_from_string(to_string(t)), t) << to_string(t);
    }
}

TEST(Names, IntakeKindsReadBackFromTheirNames) {
  EXPECT_EQ(intake_kind_names(), (std::vector<std::string>{"as is", "repaired", "reconstructed"}));
  for (IntakeKind kind : {IntakeKind::kAsIs, IntakeKind::kRepaired, IntakeKind::kReconstructed})
    EXPECT_EQ(intake_kind_from_string(intake_kind_name(kind)), kind);
  EXPECT_THROW(intake_kind_from_string("refused"), InputError);
}

TEST(Names, ABadKindVerdictOrTheoremNameIsAnInputError) {
  EXPECT_THROW(feature_kind_from_string("fork"), InputError);
  EXPECT_THROW(feature_kind_from_short_name("double fork"), InputError);
  EXPECT_THROW(verdict_from_string("Caged"), InputError);
  for (const char* name : {"Theorem 3", "theorem 2", "Theorem 2 ", "Theorem 2 (gap reach) (reach)",
                           "(reach)", "Proposition 2 with Corollary 1 with Corollary 1"})
    EXPECT_THROW(theorem_from_string(name), InputError) << name;
  try {
    verdict_from_string("maybe");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "verdict must be caged or undecided, not maybe");
  }
}

}  // namespace
}  // namespace cagebench
