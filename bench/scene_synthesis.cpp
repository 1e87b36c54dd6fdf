#include "cagebench/bench/scene_synthesis.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/sim/world.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <regex>

namespace cagebench {

const CagingFeature* SceneSynthesis::feature() const {
  if (features.empty()) return nullptr;
  return synthesis.result.caged ? &features[synthesis.feature] : &features.front();
}

FeatureSearch scene_feature_search(const Scene& scene, const GripperModel& model) {
  const FeatureOptions options = scene_feature_options(scene);
  FeatureSearch search;
  search.necks = options.necks;
  search.forks = options.forks;
  search.min_d = options.neck.min_d;
  search.cell_size = options.neck.tet.cell_size;
  search.cell_size_name = options.neck.tet.cell_size_name;
  search.fork_min_d = closed_loop_diameter(model);
  return search;
}

SceneSynthesis synthesize_features(const Scene& scene, const SurfaceMesh& mesh,
                                   const GripperModel& model, std::vector<CagingFeature> features,
                                   const SceneSynthesisOptions& options) {
  SceneSynthesis s;
  s.features = std::move(features);
  s.method = options.method;
  s.hands = options.hands > 0 ? options.hands
                              : (scene.grippers.empty() ? 1 : scene.grippers.front().hands);
  if (s.hands != 1 && s.hands != 2) throw InputError("synthesis: hands must be 1 or 2");
  s.seed = options.seed >= 0 ? static_cast<std::uint64_t>(options.seed) : scene.seed;
  s.time_limit = options.time_limit;
  if (s.features.empty()) return s;
  SynthesisOptions synthesis;
  synthesis.seed = s.seed;
  synthesis.hands = s.hands;
  synthesis.tries_per_edge = options.tries_per_edge;
  synthesis.paper_gap = options.paper_gap;
  const Stopwatch watch;
  const double limit_ms = options.time_limit * 1000;
  synthesis.stop = [&watch, limit_ms] { return watch.elapsed_ms() >= limit_ms; };
  GripperWorld world(mesh, model);
  const SurfaceQueries queries(mesh);
  s.synthesis = s.method == SynthesisMethod::kRegion
                    ? region_certified_synthesis(world, queries, s.features, synthesis)
                    : loop_certified_synthesis(world, mesh, queries, s.features, synthesis);
  s.synthesis_ms = watch.elapsed_ms();
  return s;
}

SceneSynthesis synthesize_scene(const Scene& scene, const SurfaceMesh& mesh,
                                const GripperModel& model, const SceneSynthesisOptions& options) {
  double features_ms = 0;
  std::vector<CagingFeature> features;
  {
    const ScopedTimer timer(features_ms);
    features = detect_caging_features(mesh, scene_feature_search(scene, model));
  }
  SceneSynthesis s = synthesize_features(scene, mesh, model, std::move(features), options);
  s.features_ms = features_ms;
  return s;
}

std::map<std::string, int> attempt_failure_reasons(const CertifiedSynthesis& s) {
  // Numbers become "#", but not those naming a theorem ("Proposition 2").
  static const std::regex label("(Theorem|Proposition|Corollary|Lemma|Definition) [0-9]+");
  static const std::regex number("-?[0-9][0-9.e+-]*");
  const auto grouped = [](const std::string& why) {
    std::string result;
    std::size_t at = 0;
    for (std::sregex_iterator it(why.begin(), why.end(), label), end; it != end; ++it) {
      const auto from = static_cast<std::size_t>(it->position());
      result += std::regex_replace(why.substr(at, from - at), number, "#") + it->str();
      at = from + static_cast<std::size_t>(it->length());
    }
    return result + std::regex_replace(why.substr(at), number, "#");
  };
  std::map<std::string, int> reasons;
  const auto& attempts = s.result.attempts;
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    if (attempts[i].outcome == AttemptOutcome::kCaged) continue;
    const int k = i < s.certificate_of.size() ? s.certificate_of[i] : -1;
    if (k >= 0 && !s.certificates[k].reasons.empty())
      ++reasons[grouped(s.certificates[k].reasons.front())];
    else
      ++reasons[to_string(attempts[i].outcome)];
  }
  return reasons;
}

std::string main_failure_reason(const CertifiedSynthesis& s) {
  const std::map<std::string, int> reasons = attempt_failure_reasons(s);
  const auto most =
      std::max_element(reasons.begin(), reasons.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  if (most == reasons.end()) return "";
  return most->first + " (" + std::to_string(most->second) + " of " +
         std::to_string(s.result.attempts.size()) + " attempts)";
}

nlohmann::json to_json(const GripperModel& model, const SceneSynthesis& s) {
  using nlohmann::json;
  const CertifiedSynthesis& c = s.synthesis;
  const CagingFeature* feature = s.feature();
  json j;
  j["method"] = to_string(s.method);
  j["hands"] = s.hands;
  j["seed"] = s.seed;
  j["candidates"] = s.features.size();
  j["feature"] = feature ? to_string(feature_kind(*feature)) : "none";
  if (feature) j["feature_value"] = std::visit([](const auto& f) { return to_json(f); }, *feature);
  j["caged"] = c.result.caged;
  j["stopped"] = c.result.stopped;
  j["time_limit"] = s.time_limit;
  const json result = to_json(model, c.result);
  j["poses"] = result["poses"];
  if (c.result.caged) {
    j["loop"] = result["loop"];
    j["certificate"] = to_json(c.certificate);
  }
  j["attempts"] = json::array();
  for (std::size_t i = 0; i < c.result.attempts.size(); ++i) {
    json a = result["attempts"][i];
    const std::size_t site = c.result.attempts[i].site;
    if (site < c.site_feature.size()) a["feature"] = c.site_feature[site];
    const int k = i < c.certificate_of.size() ? c.certificate_of[i] : -1;
    if (k >= 0) {
      a["verdict"] = to_string(c.certificates[k].verdict);
      a["reasons"] = c.certificates[k].reasons;
    }
    j["attempts"].push_back(a);
  }
  j["timing_ms"] = {{"features", s.features_ms}, {"synthesis", s.synthesis_ms}};
  return j;
}

}  // namespace cagebench
