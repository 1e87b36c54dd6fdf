// Certified cage synthesis on the scenes: the feature is detected, region-based synthesis runs
// with the neck / double-fork certificate as its verifier, and the returned configuration is
// checked independently: its loop is read off the gripper again and certified from scratch, no
// link penetrates the object by more than 1 mm, and the same seed gives the same configuration
// bit for bit. Bad input to the command exits 2.

#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/world.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace cagebench {
namespace {

constexpr const char* kRefineScene = "bear_synth";

const GripperModel& pr2() {
  static const GripperModel model =
      load_gripper(std::string(CAGEBENCH_SOURCE_DIR) + "/robots/pr2_gripper.json");
  return model;
}

struct Prepared {
  Scene scene;
  SurfaceMesh mesh;
  std::vector<CagingFeature> features;
};

Prepared prepare(const std::string& scene_name) {
  Prepared p;
  p.scene = load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + scene_name + ".json");
  p.mesh = scene_object_mesh(p.scene);
  p.features = detect_caging_features(p.mesh, scene_feature_search(p.scene, pr2()));
  EXPECT_FALSE(p.features.empty()) << scene_name;
  return p;
}

SceneSynthesis synthesize(const Prepared& p, std::uint64_t seed,
                          SynthesisMethod method = SynthesisMethod::kRegion) {
  SceneSynthesisOptions options;
  options.seed = static_cast<std::int64_t>(seed);
  options.method = method;
  options.tries_per_edge = 10;
  return synthesize_features(p.scene, p.mesh, pr2(), p.features, options);
}

// Certifies the configuration from scratch: the loop read off the final gripper(s), the
// certificate computed on the mesh (not the shared queries), and the penetration of each hand.
void expect_certified_cage(const Prepared& p, const SceneSynthesis& synthesis) {
  const CertifiedSynthesis& s = synthesis.synthesis;
  ASSERT_TRUE(s.result.caged);
  ASSERT_EQ(s.result.poses.size(), static_cast<std::size_t>(p.scene.grippers.front().hands));
  const Loop loop = s.result.poses.size() == 1
                        ? caging_loop(pr2(), s.result.poses[0])
                        : two_hand_loop(pr2(), s.result.poses[0], s.result.poses[1]);
  ASSERT_EQ(loop.tools.size(), s.result.loop.tools.size());
  for (std::size_t t = 0; t < loop.tools.size(); ++t)
    ASSERT_EQ(loop.tools[t], s.result.loop.tools[t]);
  const CagingFeature& feature = *synthesis.feature();
  CertificateOptions options;
  const Neck* neck = std::get_if<Neck>(&feature);
  options.reach_tolerance = 0.05 * (neck ? neck->d : 0.0);
  const Certificate c = neck ? verify_neck(p.mesh, loop, *neck, options)
                             : verify_fork(p.mesh, loop, std::get<DoubleFork>(feature), options);
  EXPECT_EQ(c.verdict, Verdict::kCaged) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_FALSE(c.penetrates);
  EXPECT_LT(c.gap_reach, c.epsilon);
  EXPECT_LE(c.gap_reach, c.gap / 2 * (1 + 1e-8));  // half the gap, plus the rounding margin
  EXPECT_EQ(s.certificate.verdict, Verdict::kCaged);
  GripperWorld world(p.mesh, pr2());
  for (const GripperPose& pose : s.result.poses) EXPECT_LE(penetration_depth(world, pose), 1e-3);
  if (s.result.poses.size() == 2) {
    EXPECT_FALSE(grippers_overlap(pr2(), s.result.poses[0], s.result.poses[1]));
  }
}

TEST(Synth, DumbbellNeckIsCagedAndTheSameSeedGivesTheSameConfiguration) {
  const Prepared p = prepare("dumbbell");
  ASSERT_EQ(feature_kind(p.features.front()), FeatureKind::kNeck);
  const SceneSynthesis a = synthesize(p, 1), b = synthesize(p, 1);
  expect_certified_cage(p, a);
  const SynthesisResult& ra = a.synthesis.result;
  const SynthesisResult& rb = b.synthesis.result;
  ASSERT_TRUE(rb.caged);
  ASSERT_EQ(ra.attempts.size(), rb.attempts.size());
  EXPECT_EQ(ra.poses[0].phi, rb.poses[0].phi);
  EXPECT_TRUE((ra.poses[0].palm.matrix().array() == rb.poses[0].palm.matrix().array()).all());
  // Every refused attempt that reached the verifier says why.
  for (std::size_t i = 0; i + 1 < ra.attempts.size(); ++i) {
    if (a.synthesis.certificate_of[i] >= 0) {
      EXPECT_FALSE(a.synthesis.certificates[a.synthesis.certificate_of[i]].reasons.empty());
    }
  }
}

TEST(Synth, QueenWaistIsCaged) {
  const Prepared p = prepare("queen");
  ASSERT_EQ(feature_kind(p.features.front()), FeatureKind::kNeck);
  expect_certified_cage(p, synthesize(p, 1));
}

TEST(Synth, DiscEndedNecksAreCandidatesOnlyWithoutNecksWithBallEnds) {
  // The queen's base holds a flat disc too (a disc-ended neck beside the waist's): the waist
  // alone is the candidate, caged at the first attempt as before disc ends were looked for.
  const Prepared queen = prepare("queen");
  ASSERT_EQ(queen.features.size(), 1u);
  EXPECT_EQ(synthesize(queen, 1).synthesis.result.attempts.size(), 1u);
  // The spool has only its disc-ended barrel neck: its ball ends are the flanges' half thickness.
  const Prepared spool = prepare("spool");
  ASSERT_EQ(spool.features.size(), 1u);
  EXPECT_LT(feature_d(spool.features.front()), 0.001);
}

TEST(Synth, MonitorColumnIsCagedByTwoHands) {
  const Prepared p = prepare("monitor_two_hands");
  ASSERT_EQ(p.scene.grippers.front().hands, 2);
  const SceneSynthesis a = synthesize(p, 1), b = synthesize(p, 1);
  expect_certified_cage(p, a);
  EXPECT_EQ(feature_kind(*a.feature()), FeatureKind::kDoubleFork);
  ASSERT_TRUE(b.synthesis.result.caged);
  for (int h = 0; h < 2; ++h)
    EXPECT_TRUE((a.synthesis.result.poses[h].palm.matrix().array() ==
                 b.synthesis.result.poses[h].palm.matrix().array())
                    .all());
}

// The loop method finds no cage around the monitor's column with two hands: every failed attempt
// is counted under one reason, and the main reason names the most frequent with its share.
TEST(Synth, AFailedSearchSaysWhyItsAttemptsFailed) {
  const Prepared p = prepare("monitor_two_hands");
  const SceneSynthesis s = synthesize(p, 1, SynthesisMethod::kLoop);
  ASSERT_FALSE(s.synthesis.result.caged);
  const std::size_t attempts = s.synthesis.result.attempts.size();
  ASSERT_GT(attempts, 0u);
  int counted = 0, most = 0;
  for (const auto& [why, n] : attempt_failure_reasons(s.synthesis)) {
    // Measured numbers are replaced by "#"; a theorem's number stays.
    EXPECT_FALSE(std::regex_search(why, std::regex("[0-9][.e]"))) << why;
    counted += n;
    most = std::max(most, n);
  }
  EXPECT_EQ(counted, static_cast<int>(attempts));
  const std::string main = main_failure_reason(s.synthesis);
  EXPECT_NE(
      main.find(" (" + std::to_string(most) + " of " + std::to_string(attempts) + " attempts)"),
      std::string::npos)
      << main;
  // A caged search has no failure reason for its caged attempt.
  const SceneSynthesis caged = synthesize(p, 1);
  ASSERT_TRUE(caged.synthesis.result.caged);
  int failed = 0;
  for (const auto& [why, n] : attempt_failure_reasons(caged.synthesis)) failed += n;
  EXPECT_EQ(failed, static_cast<int>(caged.synthesis.result.attempts.size()) - 1);
}

// The thick dumbbell's bar (epsilon about 78 mm) is thicker than any window of one PR2 hand: the
// cageability check rules it out before any attempt, with its figures, in the library and the
// command's text and JSON.
TEST(Synth, ANeckThickerThanAnyWindowIsRuledOutBeforeTheSearch) {
  const Prepared p = prepare("dumbbell_thick");
  const SceneSynthesis s = synthesize(p, 1);
  EXPECT_FALSE(s.synthesis.result.caged);
  EXPECT_TRUE(s.synthesis.result.attempts.empty());
  ASSERT_EQ(s.synthesis.cageability.size(), p.features.size());
  const Cageability& c = s.synthesis.cageability.front();
  EXPECT_EQ(c.verdict, CageabilityVerdict::kWindowTooSmall);
  EXPECT_GT(c.epsilon, 0.07);
  EXPECT_LT(c.window_reach, c.epsilon);
  const std::string why = main_failure_reason(s.synthesis);
  EXPECT_TRUE(std::regex_search(
      why, std::regex("^neck epsilon [0-9.]+ mm: no window of the hand holds a point [0-9.]+ mm "
                      "clear of its tool curves \\(at most [0-9.]+ mm at any finger angle\\)$")))
      << why;

  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell_thick.json";
  const testing::CliResult text = testing::run_cagebench("synth " + scene);
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(text.out.find("not caged: ruled out before the search, no attempt made"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(why), std::string::npos) << text.out;
  const testing::CliResult r = testing::run_cagebench("synth " + scene + " --json");
  EXPECT_EQ(r.exit_code, 3);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["attempts"].empty());
  EXPECT_EQ(j["cageability"][0]["verdict"], "window too small");
  EXPECT_EQ(j["cageability"][0]["ruled_out"], true);
  EXPECT_EQ(j["failure_reason"], why);
}

// A cage the check lets through is still found: the packaged one-hand scenes pass it.
TEST(Synth, ThePackagedOneHandScenesPassTheCageabilityCheck) {
  for (const char* name : {"dumbbell", "queen"}) {
    const Prepared p = prepare(name);
    const SceneSynthesis s = synthesize(p, 1);
    ASSERT_FALSE(s.synthesis.cageability.empty()) << name;
    for (const Cageability& c : s.synthesis.cageability)
      EXPECT_EQ(c.verdict, CageabilityVerdict::kPossible) << name;
    EXPECT_TRUE(s.synthesis.result.caged) << name;
  }
}

// Two hands: the packaged two-hand scenes pass the check (every candidate possible) and are still
// caged; the bear's neck given a d below its epsilon is ruled out before any attempt, the figures
// in the reason.
TEST(Synth, TwoHandScenesPassTheCheckAndAnUndercutDIsRuledOut) {
  for (const char* name : {"monitor_two_hands", "bear_synth"}) {
    const Prepared p = prepare(name);
    const SceneSynthesis s = synthesize(p, 1);
    EXPECT_EQ(s.hands, 2) << name;
    ASSERT_EQ(s.synthesis.cageability.size(), p.features.size()) << name;
    for (const Cageability& c : s.synthesis.cageability)
      EXPECT_EQ(c.verdict, CageabilityVerdict::kPossible) << name;
    EXPECT_TRUE(s.synthesis.result.caged) << name;
  }
  Prepared p = prepare("bear_synth");
  ASSERT_TRUE(std::holds_alternative<Neck>(p.features.front()));
  for (CagingFeature& f : p.features)
    if (Neck* neck = std::get_if<Neck>(&f)) neck->d = 0.03;  // epsilon is about 38 mm
  const SceneSynthesis s = synthesize(p, 1);
  EXPECT_FALSE(s.synthesis.result.caged);
  EXPECT_TRUE(s.synthesis.result.attempts.empty());
  const Cageability& c = s.synthesis.cageability.front();
  EXPECT_EQ(c.verdict, CageabilityVerdict::kLoopTooWide);
  EXPECT_GT(c.epsilon, 0.03);
  const std::string why = main_failure_reason(s.synthesis);
  EXPECT_TRUE(std::regex_search(
      why, std::regex("^neck epsilon 3[0-9.]+ mm: every loop around its path reaches at least "
                      "3[0-9.]+ mm from its tool curves \\(rho\\(l\\) >= epsilon\\), needs "
                      "below d 30 mm$")))
      << why;
}

// A failed search explains itself per feature: the attempts counted by reason add up, and the
// best gap reach reached is a failed attempt's, above its epsilon.
TEST(Synth, AFailedSearchGivesEachFeaturesBestMargins) {
  const Prepared p = prepare("monitor_two_hands");
  const SceneSynthesis s = synthesize(p, 1, SynthesisMethod::kLoop);
  ASSERT_FALSE(s.synthesis.result.caged);
  const std::vector<FeatureFailures> failures = feature_failures(s.synthesis);
  ASSERT_FALSE(failures.empty());
  int total = 0;
  bool gap = false;
  for (const FeatureFailures& f : failures) {
    int counted = 0;
    for (const auto& [why, n] : f.reasons) counted += n;
    EXPECT_EQ(counted, f.attempts);
    total += f.attempts;
    for (const ConditionMargin& m : f.best) {
      ASSERT_LT(m.attempt, s.synthesis.result.attempts.size());
      if (m.condition == "gap reach") {
        gap = true;
        EXPECT_GE(m.value, m.limit);
        // No attempt of this feature came closer.
        for (std::size_t i = 0; i < s.synthesis.result.attempts.size(); ++i) {
          const int k = s.synthesis.certificate_of[i];
          if (k < 0 || s.synthesis.site_feature[s.synthesis.result.attempts[i].site] != f.feature)
            continue;
          const Certificate& c = s.synthesis.certificates[k];
          if (c.gap > 0 && !(c.gap_reach < c.epsilon)) {
            EXPECT_GE(c.gap_reach - c.epsilon, m.value - m.limit - 1e-15);
          }
        }
      }
    }
  }
  EXPECT_EQ(total, static_cast<int>(s.synthesis.result.attempts.size()));
  EXPECT_TRUE(gap);
  // The features' times split the synthesis up to its last attempt: each attempt ends after the
  // one before, within the synthesis time, and the times add up to the last attempt's end.
  double last = 0, spent = 0;
  for (const Attempt& a : s.synthesis.result.attempts) {
    EXPECT_GE(a.end_ms, last);
    last = a.end_ms;
  }
  EXPECT_GT(last, 0);
  EXPECT_LE(last, s.synthesis_ms);
  for (const FeatureFailures& f : failures) {
    EXPECT_GE(f.time_ms, 0);
    spent += f.time_ms;
  }
  EXPECT_NEAR(spent, last, 1e-6 * last);
  // The closest text names the smallest gap excess over all features, in millimetres.
  const ConditionMargin* closest = nullptr;
  for (const FeatureFailures& f : failures)
    for (const ConditionMargin& m : f.best)
      if (m.condition == "gap reach" &&
          (!closest || m.value - m.limit < closest->value - closest->limit))
        closest = &m;
  ASSERT_NE(closest, nullptr);
  const std::string text = closest_margins_text(s.synthesis);
  EXPECT_EQ(text.rfind("closest: ", 0), 0u) << text;
  EXPECT_NE(text.find(margin_text(*closest)), std::string::npos) << text;
  EXPECT_NE(margin_text(*closest).find(" mm, needs below "), std::string::npos);
}

// With five approach directions per site the region method finds no two-hand cage around the
// bear's neck for seed 1 (its best attempts miss the gap condition by a millimetre); refinement
// starts from those attempts and moves the hands until the certificate holds. The cage is
// certified from scratch here and by `verify`, and the same seed gives the same cage.
TEST(Synth, RefinementCagesWhereTheRegionMethodDoesNot) {
  const Prepared p = prepare(kRefineScene);
  SceneSynthesisOptions options;
  options.seed = 1;
  options.tries_per_edge = 5;
  const SceneSynthesis region = synthesize_features(p.scene, p.mesh, pr2(), p.features, options);
  EXPECT_FALSE(region.synthesis.result.caged);
  EXPECT_FALSE(region.synthesis.result.stopped());
  const SceneSynthesis refined = synthesize(p, 1, SynthesisMethod::kRefine);
  expect_certified_cage(p, refined);
  // Its first attempts are the region method's, then the refinement's.
  ASSERT_GT(refined.synthesis.result.attempts.size(), region.synthesis.result.attempts.size());
  // Deterministic: the same seed gives the same cage.
  const SceneSynthesis again = synthesize(p, 1, SynthesisMethod::kRefine);
  ASSERT_TRUE(again.synthesis.result.caged);
  EXPECT_EQ(again.synthesis.result.attempts.size(), refined.synthesis.result.attempts.size());
  EXPECT_TRUE((again.synthesis.result.poses[0].palm.matrix().array() ==
               refined.synthesis.result.poses[0].palm.matrix().array())
                  .all());

  const std::string dir = testing::fresh_temp_dir("synth_refine");
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + kRefineScene + ".json";
  const testing::CliResult r =
      testing::run_cagebench("synth " + scene + " --method refine --tries 10 --json", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "refine");
  std::ofstream(dir + "/loop.json") << j["loop"].dump();
  std::ofstream(dir + "/neck.json") << j["feature_value"].dump();
  ASSERT_EQ(testing::run_cagebench("object " + scene + " --out " + dir + "/object.off").exit_code,
            0);
  const testing::CliResult v =
      testing::run_cagebench("verify --json --mesh " + dir + "/object.off --loop " + dir +
                             "/loop.json --neck " + dir + "/neck.json");
  ASSERT_EQ(v.exit_code, 0) << v.err << v.out;
  EXPECT_EQ(nlohmann::json::parse(v.out)["verdict"], "caged");
}

// The bear's neck is a short groove (epsilon about 0.63 d): two hands opposite each other, fingers
// open, with the fingertips against the neck's sides, leave joins of about 1.5 epsilon (within
// Corollary 1's sharp form) and a window whose reach is below d.
TEST(Synth, BearNeckIsCagedByTwoHandsAndTheSameSeedGivesTheSameConfiguration) {
  const Prepared p = prepare("bear_synth");
  ASSERT_EQ(p.scene.grippers.front().hands, 2);
  ASSERT_EQ(feature_kind(p.features.front()), FeatureKind::kNeck);
  SceneSynthesisOptions options;
  options.seed = 1;
  const SceneSynthesis a = synthesize_features(p.scene, p.mesh, pr2(), p.features, options);
  const SceneSynthesis b = synthesize_features(p.scene, p.mesh, pr2(), p.features, options);
  expect_certified_cage(p, a);
  EXPECT_EQ(to_string(a.synthesis.certificate.theorem),
            "Theorem 2 (reach) with Corollary 1 (gap reach)");
  EXPECT_LT(a.synthesis.certificate.rho, a.synthesis.certificate.d);
  ASSERT_TRUE(b.synthesis.result.caged);
  ASSERT_EQ(a.synthesis.result.attempts.size(), b.synthesis.result.attempts.size());
  for (int h = 0; h < 2; ++h) {
    EXPECT_EQ(a.synthesis.result.poses[h].phi, b.synthesis.result.poses[h].phi);
    EXPECT_TRUE((a.synthesis.result.poses[h].palm.matrix().array() ==
                 b.synthesis.result.poses[h].palm.matrix().array())
                    .all());
  }
}

TEST(Synth, DumbbellIsCagedByTheLoopMethod) {
  const Prepared p = prepare("dumbbell");
  const SceneSynthesis s = synthesize(p, 1, SynthesisMethod::kLoop);
  expect_certified_cage(p, s);
  EXPECT_EQ(s.method, SynthesisMethod::kLoop);
}

TEST(SynthCommand, PaperGapHoldsTheCertificateToThePapersCondition) {
  const testing::CliResult r = testing::run_cagebench("synth " + std::string(CAGEBENCH_SOURCE_DIR) +
                                                      "/scenes/dumbbell.json --paper-gap --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["caged"].get<bool>());
  EXPECT_TRUE(j["certificate"]["paper_gap"].get<bool>());
  EXPECT_LT(j["certificate"]["gap"].get<double>(), j["certificate"]["epsilon"].get<double>());
}

// The loop method on the two-hand monitor refuses every attempt (702 of them, about a second):
// with a time limit of 1 ms the search stops after few or none (the surface loop it fits the
// gripper to takes longer), says so, and exits 3 (no cage).
TEST(SynthCommand, TheTimeLimitStopsTheSearchAndSaysSo) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/monitor_two_hands.json";
  const testing::CliResult r =
      testing::run_cagebench("synth " + scene + " --method loop --time-limit 0.001 --json");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["caged"].get<bool>());
  EXPECT_TRUE(j["stopped"].get<bool>());
  EXPECT_EQ(j["time_limit"].get<double>(), 0.001);
  EXPECT_LT(j["attempts"].size(), 702u);
  const testing::CliResult text =
      testing::run_cagebench("synth " + scene + " --method loop --time-limit 0.001");
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(text.out.find("not caged: stopped at the time limit (0.001 s) after "),
            std::string::npos)
      << text.out;
  // Without a limit that ends it, the same search makes every attempt.
  const testing::CliResult whole =
      testing::run_cagebench("synth " + scene + " --method loop --json");
  ASSERT_EQ(whole.exit_code, 3) << whole.err;
  const nlohmann::json all = nlohmann::json::parse(whole.out);
  EXPECT_FALSE(all["stopped"].get<bool>());
  EXPECT_EQ(all["attempts"].size(), 702u);
}

// The same search with an attempt budget stops after exactly that many attempts, shared by the
// monitor's candidate features, and makes the same attempts on every run.
TEST(SynthCommand, TheAttemptBudgetStopsTheSearchAtTheSameAttempt) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/monitor_two_hands.json";
  const std::string command = "synth " + scene + " --method loop --max-attempts 40";
  std::vector<nlohmann::json> runs;
  for (int k = 0; k < 2; ++k) {
    const testing::CliResult r = testing::run_cagebench(command + " --json");
    ASSERT_EQ(r.exit_code, 3) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["stopped"].get<bool>());
    EXPECT_EQ(j["stopped_by"], "attempt budget");
    EXPECT_EQ(j["max_attempts"], 40);
    EXPECT_EQ(j["attempts"].size(), 40u);
    runs.push_back(j["attempts"]);
  }
  EXPECT_EQ(runs[0], runs[1]);
  const testing::CliResult text = testing::run_cagebench(command);
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(text.out.find("not caged: stopped at the attempt budget (40 attempts), none certified"),
            std::string::npos)
      << text.out;
  const testing::CliResult bad = testing::run_cagebench(command + " --max-attempts -1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--max-attempts"), std::string::npos) << bad.err;
}

TEST(SynthCommand, BadInputExitsTwo) {
  EXPECT_EQ(testing::run_cagebench("synth /nonexistent/scene.json").exit_code, 2);
  EXPECT_EQ(testing::run_cagebench("synth " + std::string(CAGEBENCH_SOURCE_DIR) +
                                   "/scenes/dumbbell.json --hands 3")
                .exit_code,
            2);
}

}  // namespace
}  // namespace cagebench
