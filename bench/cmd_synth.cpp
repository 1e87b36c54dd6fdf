// `cagebench synth`: a gripper configuration that cages a scene's object, certified.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

namespace cagebench::cli::synth_command {
namespace {

std::string vec_text(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

void print_text(const std::string& name, const GripperModel& model, const SceneSynthesis& scene) {
  const CertifiedSynthesis& s = scene.synthesis;
  const CagingFeature& feature = *scene.feature();
  const SynthesisResult& r = s.result;
  std::cout << name << ": " << feature_name(feature);
  if (is_handle(feature))
    std::cout << " (epsilon_h " << feature_epsilon(feature) << ")";
  else
    std::cout << " (d " << feature_d(feature) << ", epsilon " << feature_epsilon(feature) << ")";
  std::cout << ", " << scene.features.size() << " candidate feature(s), " << to_string(scene.method)
            << " method, " << scene.hands << " hand(s)\n";
  if (r.caged) {
    std::cout << "caged by " << to_string(s.certificate.theorem) << " after " << r.attempts.size()
              << " attempts\n";
    const bool sliding = std::any_of(model.joints.begin(), model.joints.end(), [&](const auto& j) {
      return j.name == model.finger_angle_joint && j.type == JointType::kPrismatic;
    });
    for (std::size_t h = 0; h < r.poses.size(); ++h) {
      const GripperPose& p = r.poses[h];
      std::cout << "  hand " << h + 1 << ": palm at " << vec_text(p.palm.translation())
                << ", approach " << vec_text(p.palm.linear().col(0))
                << (sliding ? ", finger travel " : ", finger angle ") << p.phi
                << (sliding ? " m" : " rad") << " (gap " << gap(model, p.phi) << " m)\n";
    }
    std::cout << "  loop: " << r.loop.tools.size() << " tool curve(s), gap epsilon' "
              << s.certificate.gap << ", epsilon " << s.certificate.epsilon;
    if (s.certificate.reach_checked) std::cout << ", rho(l) <= " << s.certificate.rho;
    if (s.certificate.is_handle())
      std::cout << ", lk(l, h) " << s.certificate.handle.lk << '\n';
    else
      std::cout << ", d " << s.certificate.d << '\n';
  } else if (r.attempts.empty() && !main_failure_reason(s).empty()) {
    std::cout << "not caged: ruled out before the search, no attempt made\n";
  } else if (r.attempts.empty() && scene.method == SynthesisMethod::kLoop &&
             std::all_of(scene.features.begin(), scene.features.end(),
                         [](const CagingFeature& f) { return is_handle(f); })) {
    std::cout << "not caged: the loop method builds no surface loop around a handle, no attempt "
                 "made (--method region or refine cages through it)\n";
  } else if (r.stop == SearchStop::kAttemptBudget) {
    std::cout << "not caged: stopped at the attempt budget (" << scene.max_attempts
              << " attempts), none certified\n";
  } else if (r.stopped()) {
    std::cout << "not caged: stopped at the time limit (" << scene.time_limit << " s) after "
              << r.attempts.size() << " attempts, none certified\n";
  } else {
    std::cout << "not caged: " << r.attempts.size() << " attempts failed\n";
  }
  std::map<std::string, int> counts;
  for (const Attempt& a : r.attempts) ++counts[to_string(a.outcome)];
  std::cout << "attempts:";
  for (const auto& [outcome, n] : counts) std::cout << ' ' << outcome << " " << n << ';';
  std::cout << '\n';
  for (std::size_t k = 0; k < s.cageability.size(); ++k) {
    const Cageability& c = s.cageability[k];
    std::cout << "cageability of feature " << k << ": " << to_string(c.verdict);
    if (c.ruled_out()) std::cout << ": " << cageability_reason(c);
    std::cout << '\n';
  }
  if (r.caged) {
    const std::map<std::string, int> reasons = attempt_failure_reasons(s);
    if (!reasons.empty()) {
      std::cout << "why attempts failed (# stands for the attempt's numbers):\n";
      for (const auto& [why, n] : reasons) std::cout << "  " << n << "x " << why << '\n';
    }
  } else {
    for (const FeatureFailures& f : feature_failures(s)) {
      std::cout << "feature " << f.feature << ": " << f.attempts << " failed attempts in "
                << f.time_ms << " ms (# stands for the attempt's numbers):\n";
      for (const auto& [why, n] : f.reasons) std::cout << "  " << n << "x " << why << '\n';
      for (const ConditionMargin& m : f.best)
        std::cout << "  best " << margin_text(m) << ", attempt " << m.attempt << '\n';
    }
  }
  std::cout << "time: features " << scene.features_ms << " ms, synthesis " << scene.synthesis_ms
            << " ms\n";
}

const CommandRegistration registration{Command{
    "synth",
    "Find a gripper configuration that cages the scene's object around its neck or double "
    "fork, or through a handle when the scene's features find handles, certified (Algorithms "
    "4, 5, 6; Handle linking).",
    70, [](CLI::App& app) {
      struct Options {
        std::string scene, gripper, method = "region";
        int hands = 0;
        std::int64_t seed = -1;
        int tries = 50;
        double time_limit = 10;
        std::size_t max_attempts = 0;
        bool json = false, paper_gap = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("SCENE", o->scene, "Scene file (scenes/README.md) or a mesh in metres")
          ->required();
      app.add_option("--method", o->method,
                     "region (Algorithms 5, 6), loop (Algorithm 4) or refine (a short region "
                     "search, then a local search on the certificate's margins)")
          ->check(CLI::IsMember(synthesis_method_names()));
      app.add_option("--gripper", o->gripper,
                     "Gripper description (JSON) or URDF annotation (robots/README.md); default: "
                     "the scene's gripper, else the PR2");
      app.add_option("--hands", o->hands, "1 or 2 grippers (default: the scene's)")
          ->transform(integer_in({1, 2, std::nullopt}));
      app.add_option("--seed", o->seed, "Random seed (default: the scene's)")
          ->transform(integer_in(kSeedRange));
      app.add_option("--tries", o->tries, "Approach directions per edge (default 50)")
          ->transform(integer_in(kCountRange));
      app.add_option("--time-limit", o->time_limit,
                     "Seconds the search may take (feature detection not counted; default 10): it "
                     "stops at the first attempt after them and says so")
          ->check(number_in(kSynthesisTimeRange));
      app.add_option("--max-attempts", o->max_attempts,
                     "Attempts the search may make (0: no bound, the default): it stops before the "
                     "next one and says so; unlike the time limit, the same on any machine")
          ->transform(integer_in(kAttemptBudgetRange));
      app.add_flag("--paper-gap", o->paper_gap,
                   "Hold gaps to the paper's Corollary 1, epsilon' < epsilon, instead of its sharp "
                   "form (every gap point closer than epsilon to the tools; docs/conditions.md)");
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        const ObjectInput object = load_object_argument(o->scene, RepairRequest{});
        Scene scene;
        if (std::filesystem::path(o->scene).extension() == ".json") scene = load_scene(o->scene);
        const GripperModel model =
            load_gripper(o->gripper.empty() ? scene_gripper_path(scene) : o->gripper);
        SceneSynthesisOptions options;
        options.method = synthesis_method_from_string(o->method);
        options.hands = o->hands;
        options.seed = o->seed;
        options.tries_per_edge = o->tries;
        options.paper_gap = o->paper_gap;
        options.time_limit = o->time_limit;
        options.max_attempts = o->max_attempts;
        const SceneSynthesis s = synthesize_scene(scene, object.mesh, model, options);
        if (o->json) {
          nlohmann::json j = to_json(model, s);
          j["object"] = object.name;
          j["gripper"] = model.name;
          std::cout << j.dump(2) << '\n';
        } else if (s.features.empty()) {
          std::cout << object.name
                    << (scene.features.handles ? ": no handle, neck or double fork found"
                                               : ": no neck and no double fork found")
                    << "; nothing to cage\n";
        } else {
          print_text(object.name, model, s);
        }
        return s.synthesis.result.caged ? kExitOk : kExitNoResult;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::synth_command
