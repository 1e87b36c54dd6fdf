#include "cagebench/bench/scene_synthesis.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/handle_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/sim/refine_synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <regex>
#include <sstream>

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
  search.handles = scene.features.handles;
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
  s.max_attempts = options.max_attempts;
  if (s.features.empty()) return s;
  SynthesisOptions synthesis;
  synthesis.seed = s.seed;
  synthesis.hands = s.hands;
  synthesis.tries_per_edge = options.tries_per_edge;
  synthesis.paper_gap = options.paper_gap;
  const Stopwatch watch;
  const double limit_ms = options.time_limit * 1000;
  synthesis.stop = [&watch, limit_ms] { return watch.elapsed_ms() >= limit_ms; };
  synthesis.max_attempts = options.max_attempts;
  synthesis.clock = [&watch] { return watch.elapsed_ms(); };
  const SurfaceQueries queries(mesh);
  // A scene whose every candidate the cageability check rules out is not searched at all.
  std::vector<Cageability> checks;
  for (const CagingFeature& f : s.features)
    checks.push_back(feature_cageability(model, queries, f, s.hands));
  if (std::all_of(checks.begin(), checks.end(),
                  [](const Cageability& c) { return c.ruled_out(); })) {
    s.synthesis.cageability = std::move(checks);
    s.synthesis_ms = watch.elapsed_ms();
    return s;
  }
  GripperWorld world(mesh, model);
  switch (s.method) {
    case SynthesisMethod::kRegion:
      s.synthesis = region_certified_synthesis(world, queries, s.features, synthesis);
      break;
    case SynthesisMethod::kLoop:
      s.synthesis = loop_certified_synthesis(world, mesh, queries, s.features, synthesis);
      break;
    case SynthesisMethod::kRefine:
      s.synthesis = refine_certified_synthesis(world, queries, s.features, synthesis);
      break;
  }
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
  if (most == reasons.end()) {
    for (const Cageability& c : s.cageability)
      if (c.ruled_out()) return cageability_reason(c);
    return "";
  }
  return most->first + " (" + std::to_string(most->second) + " of " +
         std::to_string(s.result.attempts.size()) + " attempts)";
}

namespace {

std::string millimetres(double metres) {
  std::ostringstream out;
  out << std::setprecision(metres < 0.01 ? 2 : 3) << 1000 * metres;
  return out.str();
}

}  // namespace

std::string cageability_reason(const Cageability& c) {
  const std::string eps = millimetres(c.epsilon);
  const std::string head =
      (c.handle ? std::string("handle epsilon_h ") : to_string(c.feature) + " epsilon ") + eps +
      " mm: ";
  switch (c.verdict) {
    case CageabilityVerdict::kWindowTooSmall:
      return head + "no window of the hand holds a point " + eps +
             " mm clear of its tool curves (at most " + millimetres(c.window_reach) +
             " mm at any finger angle)";
    case CageabilityVerdict::kGapTooWide:
      return head + "where the window holds a point " + eps +
             " mm clear of the tool curves, the gap reaches at least " + millimetres(c.gap_reach) +
             " mm from them (pads at least " + millimetres(c.gap) + " mm apart), needs below " +
             eps + " mm";
    case CageabilityVerdict::kLoopTooWide:
      if (c.feature == FeatureKind::kNeck)
        return head + "every loop around its path reaches at least " + eps +
               " mm from its tool curves (rho(l) >= epsilon), needs below d " + millimetres(c.d) +
               " mm";
      return head + "every loop around its paths spans at least " + millimetres(c.loop_size) +
             " mm (diam(S(l)) >= sqrt(8/3) epsilon), needs below d " + millimetres(c.d) + " mm";
    case CageabilityVerdict::kPossible:
    case CageabilityVerdict::kNotChecked:
      break;
  }
  return "";
}

std::vector<FeatureFailures> feature_failures(const CertifiedSynthesis& s, double max_penetration) {
  std::map<std::size_t, FeatureFailures> by_feature;
  const auto& attempts = s.result.attempts;
  auto keep_smaller = [](FeatureFailures& f, const std::string& condition, double value,
                         double limit, std::size_t attempt, bool above) {
    for (ConditionMargin& m : f.best)
      if (m.condition == condition) {
        if (above ? value - limit > m.value - m.limit : value - limit < m.value - m.limit)
          m = {condition, value, limit, attempt};
        return;
      }
    f.best.push_back({condition, value, limit, attempt});
  };
  double previous_end = 0;
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const Attempt& a = attempts[i];
    const double took = std::max(0.0, a.end_ms - previous_end);
    previous_end = std::max(previous_end, a.end_ms);
    if (a.outcome == AttemptOutcome::kCaged) continue;
    const std::size_t feature = a.site < s.site_feature.size() ? s.site_feature[a.site] : 0;
    FeatureFailures& f = by_feature[feature];
    f.feature = feature;
    ++f.attempts;
    f.time_ms += took;
    CertifiedSynthesis one;  // this attempt alone, to group its reason as the whole is grouped
    one.result.attempts = {a};
    const int k = i < s.certificate_of.size() ? s.certificate_of[i] : -1;
    if (k >= 0) {
      one.certificates = {s.certificates[k]};
      one.certificate_of = {0};
    }
    for (const auto& [why, n] : attempt_failure_reasons(one)) f.reasons[why] += n;
    if (a.outcome == AttemptOutcome::kPenetration)
      keep_smaller(f, "penetration", a.penetration, max_penetration, i, false);
    if (k < 0) continue;
    const Certificate& c = s.certificates[k];
    if (c.gap > 0 && !(c.gap_reach < c.epsilon))
      keep_smaller(f, "gap reach", c.gap_reach, c.epsilon, i, false);
    if (c.paths.empty()) continue;  // refused by its gap before the full certificate
    if (c.penetrates) keep_smaller(f, "clearance", c.clearance, 0, i, true);
    const bool neck = c.feature == FeatureKind::kNeck;
    const double size = neck && c.reach_checked ? std::min(c.rho, c.diam_S) : c.diam_S;
    if (!(size < c.d)) keep_smaller(f, neck ? "reach" : "diam(S(l))", size, c.d, i, false);
  }
  std::vector<FeatureFailures> out;
  for (auto& [k, f] : by_feature) out.push_back(std::move(f));
  return out;
}

std::string margin_text(const ConditionMargin& m) {
  return m.condition + " " + millimetres(m.value) + " mm, needs " +
         (m.condition == "clearance" ? "above " : "below ") + millimetres(m.limit) + " mm";
}

std::string closest_margins_text(const CertifiedSynthesis& s, double max_penetration) {
  if (s.result.caged) return "";
  std::vector<ConditionMargin> best;
  for (const FeatureFailures& f : feature_failures(s, max_penetration))
    for (const ConditionMargin& m : f.best) {
      const bool above = m.condition == "clearance";
      const auto same = std::find_if(best.begin(), best.end(), [&](const ConditionMargin& b) {
        return b.condition == m.condition;
      });
      if (same == best.end())
        best.push_back(m);
      else if (above ? m.value - m.limit > same->value - same->limit
                     : m.value - m.limit < same->value - same->limit)
        *same = m;
    }
  std::string text;
  for (const ConditionMargin& m : best)
    text += (text.empty() ? "closest: " : "; ") + margin_text(m);
  return text;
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
  j["feature"] = feature ? feature_name(*feature) : "none";
  if (feature) j["feature_value"] = std::visit([](const auto& f) { return to_json(f); }, *feature);
  j["caged"] = c.result.caged;
  j["stopped"] = c.result.stopped();
  if (c.result.stopped()) j["stopped_by"] = to_string(c.result.stop);
  j["time_limit"] = s.time_limit;
  j["max_attempts"] = s.max_attempts;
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
  j["cageability"] = json::array();
  for (std::size_t k = 0; k < c.cageability.size(); ++k) {
    const Cageability& check = c.cageability[k];
    json one = {{"feature", k},
                {"verdict", to_string(check.verdict)},
                {"ruled_out", check.ruled_out()},
                {"epsilon", check.epsilon}};
    if (check.verdict == CageabilityVerdict::kLoopTooWide) {
      one["d"] = check.d;
      one["loop_size"] = check.loop_size;
      one["reason"] = cageability_reason(check);
    } else if (check.ruled_out()) {
      one["window_reach"] = check.window_reach;
      if (std::isfinite(check.gap_reach)) one["gap_reach"] = check.gap_reach;
      one["gap"] = check.gap;
      one["reason"] = cageability_reason(check);
    }
    j["cageability"].push_back(one);
  }
  if (!c.result.caged) {
    j["failures"] = json::array();
    for (const FeatureFailures& f : feature_failures(c)) {
      json one = {{"feature", f.feature},
                  {"attempts", f.attempts},
                  {"reasons", f.reasons},
                  {"time_ms", f.time_ms}};
      one["best"] = json::array();
      for (const ConditionMargin& m : f.best)
        one["best"].push_back({{"condition", m.condition},
                               {"value", m.value},
                               {"limit", m.limit},
                               {"attempt", m.attempt}});
      j["failures"].push_back(one);
    }
    const std::string why = main_failure_reason(c);
    if (!why.empty()) j["failure_reason"] = why;
  }
  j["timing_ms"] = {{"features", s.features_ms}, {"synthesis", s.synthesis_ms}};
  return j;
}

}  // namespace cagebench
