#include "cagebench/bench/stage_results.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

namespace cagebench::cli {

using nlohmann::json;

namespace {

// A planner configuration's "verdict" for an opened control, which the certificate did not judge.
const char* const kOpenedVerdict = "opened";

// A non-negative integer: a count, an index or a seed.
std::size_t read_count(const JsonField& field) {
  return static_cast<std::size_t>(field.integer_in(kNonNegativeInteger));
}

// A seed: a non-negative integer below 2^63.
std::uint64_t read_seed(const JsonField& field) {
  return static_cast<std::uint64_t>(field.integer_in(kSeedRange));
}

// A count that fits an int (trials, escapes, runs, hands): [0, 2147483647].
int read_int(const JsonField& field) {
  return static_cast<int>(field.integer_in(
      IntegerRange{0, static_cast<std::uint64_t>(std::numeric_limits<int>::max()), std::nullopt}));
}

// A synthesis method by its name (synthesis_method_names()).
SynthesisMethod read_method(const JsonField& field) {
  return synthesis_method_from_string(field.one_of(synthesis_method_names()));
}

// A theorem by its name (theorem_from_string); a bad name fails at the field.
Theorem read_theorem(const JsonField& field) {
  const std::string name = field.string();
  try {
    return theorem_from_string(name);
  } catch (const InputError& e) {
    field.fail(e.what());
  }
}

// The intake's "kind" of an object it refused (beside intake_kind_names()).
constexpr const char* kIntakeRefused = "refused";

// "none" stands for no feature.
constexpr const char* kNoFeature = "none";

// A synthesis that caged (or tried) a handle: not one of the FeatureKinds.
constexpr const char* kHandleFeature = "handle";

// The synthesis stage's "candidates_from": the features stage's candidates, or detected anew.
constexpr const char* kCandidatesFromFeatures = "features stage";
constexpr const char* kCandidatesDetected = "detected";

// An array of the JSON of each item.
template <class T>
json json_array(const std::vector<T>& items) {
  json a = json::array();
  for (const T& item : items) a.push_back(to_json(item));
  return a;
}

// The items read from each element of an array.
template <class Read>
auto read_array(const JsonField& field, Read read) {
  std::vector<decltype(read(field))> items;
  for (const JsonField& element : field.elements()) items.push_back(read(element));
  return items;
}

// The trials under `key`, when the object has them.
std::optional<EscapeTrialsResult> optional_trials(const JsonField& field, const char* key) {
  if (const auto trials = field.optional_member(key)) return escape_trials_from_json(*trials);
  return std::nullopt;
}

}  // namespace

CertificateSummary certificate_summary(const Certificate& c) {
  return {c.verdict, c.theorem, c.gap, c.gap_reach, c.epsilon};
}

json to_json(const CertificateSummary& c) {
  return {{"verdict", to_string(c.verdict)},
          {"theorem", to_string(c.theorem)},
          {"gap", c.gap},
          {"gap_reach", c.gap_reach},
          {"epsilon", c.epsilon}};
}

CertificateSummary certificate_summary_from_json(const JsonField& f) {
  CertificateSummary c;
  c.verdict = verdict_from_string(f.member("verdict").one_of(verdict_names()));
  c.theorem = read_theorem(f.member("theorem"));
  c.gap = f.member("gap").number();
  c.gap_reach = f.member("gap_reach").number();
  c.epsilon = f.member("epsilon").number();
  return c;
}

json to_json(const IntakeStageResult& r) {
  if (r.refused) return {{"kind", kIntakeRefused}, {"reason", *r.refused}};
  return to_json(r.report);
}

IntakeStageResult intake_stage_from_json(const JsonField& f) {
  IntakeStageResult r;
  std::vector<std::string> kinds = intake_kind_names();
  kinds.push_back(kIntakeRefused);
  if (f.member("kind").one_of(kinds) == kIntakeRefused) {
    f.require_object({"kind", "reason"});
    r.refused = f.member("reason").string();
    return r;
  }
  r.report = intake_report_from_json(f);
  return r;
}

HandleStageResult handle_stage_result(const HandleAnalysis& a) {
  HandleStageResult h;
  h.genus = a.genus;
  h.handle_loops = a.count(SurfaceLoopKind::kHandle);
  h.tunnel_loops = a.count(SurfaceLoopKind::kTunnel);
  h.mixed_loops = a.count(SurfaceLoopKind::kMixed);
  h.spurious_loops = a.spurious_loops;
  h.min_tunnel_size = a.min_tunnel_size;
  for (const InteriorLoop& l : a.interior)
    if (l.inside) {
      ++h.interior_inside;
      h.clearance = h.clearance ? std::min(*h.clearance, l.clearance) : l.clearance;
    }
  for (const SurfaceHomologyLoop& l : a.loops)
    h.shortest_loop = h.shortest_loop ? std::min(*h.shortest_loop, l.length) : l.length;
  return h;
}

json to_json(const FeaturesStageResult& f) {
  json j = {{"surface_vertices", f.surface_vertices}, {"surface_faces", f.surface_faces}};
  json timing = json::object();
  if (f.necks) {
    j["necks"] = json_array(f.necks->necks);
    j["tet_vertices"] = f.necks->tet_vertices;
    j["min_d"] = f.necks->min_d;
    timing["tetrahedralisation"] = f.necks->tetrahedralisation_ms;
    timing["necks"] = f.necks->necks_ms;
  }
  if (f.forks) {
    j["forks"] = json_array(f.forks->forks);
    j["skeleton_vertices"] = f.forks->skeleton_vertices;
    timing["skeleton"] = f.forks->skeleton_ms;
    timing["forks"] = f.forks->forks_ms;
  }
  if (f.handles) {
    const HandleStageResult& h = *f.handles;
    j["handles"] = {{"genus", h.genus},
                    {"handle_loops", h.handle_loops},
                    {"tunnel_loops", h.tunnel_loops},
                    {"mixed_loops", h.mixed_loops},
                    {"spurious_loops", h.spurious_loops},
                    {"min_tunnel_size", h.min_tunnel_size},
                    {"interior_inside", h.interior_inside},
                    {"clearance", h.clearance ? json(*h.clearance) : json()},
                    {"shortest_loop", h.shortest_loop ? json(*h.shortest_loop) : json()}};
    timing["handles"] = h.handles_ms;
  }
  j["timing_ms"] = timing;
  return j;
}

FeaturesStageResult features_stage_from_json(const JsonField& f) {
  FeaturesStageResult r;
  r.surface_vertices = read_count(f.member("surface_vertices"));
  r.surface_faces = read_count(f.member("surface_faces"));
  const JsonField timing = f.member("timing_ms");
  if (const auto necks = f.optional_member("necks")) {
    NeckStageResult n;
    n.necks = read_array(*necks, [](const JsonField& e) { return neck_from_json(e); });
    n.tet_vertices = read_count(f.member("tet_vertices"));
    n.min_d = f.member("min_d").number();
    n.tetrahedralisation_ms = timing.member("tetrahedralisation").number();
    n.necks_ms = timing.member("necks").number();
    r.necks = std::move(n);
  }
  if (const auto forks = f.optional_member("forks")) {
    ForkStageResult d;
    d.forks = read_array(*forks, [](const JsonField& e) { return fork_from_json(e); });
    d.skeleton_vertices = read_count(f.member("skeleton_vertices"));
    d.skeleton_ms = timing.member("skeleton").number();
    d.forks_ms = timing.member("forks").number();
    r.forks = std::move(d);
  }
  if (const auto handles = f.optional_member("handles")) {
    HandleStageResult h;
    h.genus = read_int(handles->member("genus"));
    h.handle_loops = read_count(handles->member("handle_loops"));
    h.tunnel_loops = read_count(handles->member("tunnel_loops"));
    h.mixed_loops = read_count(handles->member("mixed_loops"));
    h.spurious_loops = read_count(handles->member("spurious_loops"));
    h.min_tunnel_size = handles->member("min_tunnel_size").number();
    h.interior_inside = read_count(handles->member("interior_inside"));
    for (auto [key, value] :
         {std::pair{"clearance", &h.clearance}, std::pair{"shortest_loop", &h.shortest_loop}}) {
      const JsonField field = handles->member(key);
      if (!field.value().is_null()) *value = field.number();
    }
    h.handles_ms = timing.member("handles").number();
    r.handles = std::move(h);
  }
  return r;
}

json to_json(const LoopStageEntry& e) {
  json j = {{"kind", short_name(e.kind)}, {"feature_index", e.feature_index},
            {"found", e.found},           {"length", e.length},
            {"candidates", e.candidates}, {"certificate", to_json(e.certificate)},
            {"timing_ms", e.timing_ms}};
  if (!e.found) j["reason"] = e.reason;
  if (e.loop) j["loop"] = to_json(*e.loop);
  return j;
}

LoopStageEntry loop_stage_entry_from_json(const JsonField& f) {
  LoopStageEntry e;
  e.kind = feature_kind_from_short_name(f.member("kind").one_of(feature_kind_short_names()));
  e.feature_index = read_count(f.member("feature_index"));
  e.found = f.member("found").boolean();
  e.length = f.member("length").number();
  e.candidates = read_count(f.member("candidates"));
  e.certificate = certificate_summary_from_json(f.member("certificate"));
  e.timing_ms = f.member("timing_ms").number();
  if (!e.found) e.reason = f.member("reason").string();
  if (const auto loop = f.optional_member("loop")) e.loop = loop_from_json(*loop);
  return e;
}

json to_json(const LoopsStageResult& r) {
  return {{"loops", json_array(r.loops)}};
}

LoopsStageResult loops_stage_from_json(const JsonField& f) {
  return {read_array(f.member("loops"), loop_stage_entry_from_json)};
}

json to_json(const SynthesisSeedResult& s) {
  json j = {
      {"seed", s.seed}, {"caged", s.caged}, {"attempts", s.attempts}, {"timing_ms", s.timing_ms}};
  if (s.caged) j["theorem"] = to_string(s.theorem);
  if (s.stop != SearchStop::kNone) {
    j["stopped"] = true;
    j["stopped_by"] = to_string(s.stop);
  }
  return j;
}

SynthesisSeedResult synthesis_seed_from_json(const JsonField& f) {
  SynthesisSeedResult s;
  s.seed = read_seed(f.member("seed"));
  s.caged = f.member("caged").boolean();
  s.attempts = read_count(f.member("attempts"));
  s.timing_ms = f.member("timing_ms").number();
  if (s.caged) s.theorem = read_theorem(f.member("theorem"));
  // Results written before attempt budgets existed say only "stopped": the time limit.
  if (const auto stopped = f.optional_member("stopped"); stopped && stopped->boolean())
    s.stop = SearchStop::kStopCondition;
  if (const auto by = f.optional_member("stopped_by"))
    s.stop = search_stop_from_string(by->one_of({"attempt budget", "time limit"}));
  return s;
}

json to_json(const SynthesisMethodResult& m) {
  json j = {{"method", to_string(m.method)},
            {"hands", m.hands},
            {"candidates", m.candidates},
            {"seeds", json_array(m.seeds)},
            {"caged_seeds", m.caged_seeds},
            {"success_rate", m.success_rate},
            {"attempts", m.attempts},
            {"time_per_cage_ms", m.time_per_cage_ms ? json(*m.time_per_cage_ms) : json()},
            {"feature", m.handle    ? kHandleFeature
                        : m.feature ? to_string(*m.feature)
                                    : kNoFeature},
            {"seed", m.seed},
            {"caged", m.caged}};
  if (m.certificate) j["certificate"] = to_json(*m.certificate);
  if (m.penetration_mm) j["penetration_mm"] = *m.penetration_mm;
  if (!m.failure_reason.empty()) j["failure_reason"] = m.failure_reason;
  if (!m.gripper.empty()) j["gripper"] = m.gripper;
  if (m.ruled_out) j["ruled_out"] = true;
  return j;
}

SynthesisMethodResult synthesis_method_from_json(const JsonField& f) {
  SynthesisMethodResult m;
  m.method = read_method(f.member("method"));
  m.hands = read_int(f.member("hands"));
  m.candidates = read_count(f.member("candidates"));
  m.seeds = read_array(f.member("seeds"), synthesis_seed_from_json);
  m.caged_seeds = read_int(f.member("caged_seeds"));
  m.success_rate = f.member("success_rate").number();
  m.attempts = f.member("attempts").integer();
  const JsonField time_per_cage = f.member("time_per_cage_ms");
  if (!time_per_cage.value().is_null()) m.time_per_cage_ms = time_per_cage.number();
  std::vector<std::string> features = feature_kind_names();
  features.push_back(kNoFeature);
  features.push_back(kHandleFeature);
  const std::string feature = f.member("feature").one_of(features);
  m.handle = feature == kHandleFeature;
  if (feature != kNoFeature && !m.handle) m.feature = feature_kind_from_string(feature);
  m.seed = read_seed(f.member("seed"));
  m.caged = f.member("caged").boolean();
  if (m.caged) {
    m.certificate = certificate_summary_from_json(f.member("certificate"));
    m.penetration_mm = f.member("penetration_mm").number();
  }
  if (const auto reason = f.optional_member("failure_reason")) m.failure_reason = reason->string();
  if (const auto gripper = f.optional_member("gripper")) m.gripper = gripper->non_empty_string();
  if (const auto ruled_out = f.optional_member("ruled_out")) m.ruled_out = ruled_out->boolean();
  return m;
}

json to_json(const SynthesisStageResult& r) {
  return {{"methods", json_array(r.methods)},
          {"candidates_from",
           r.candidates_from_features ? kCandidatesFromFeatures : kCandidatesDetected},
          {"timing_ms", {{"candidates", r.candidates_ms}}}};
}

SynthesisStageResult synthesis_stage_from_json(const JsonField& f) {
  SynthesisStageResult r;
  r.methods = read_array(f.member("methods"), synthesis_method_from_json);
  r.candidates_from_features =
      f.member("candidates_from").one_of({kCandidatesFromFeatures, kCandidatesDetected}) ==
      kCandidatesFromFeatures;
  r.candidates_ms = f.member("timing_ms").member("candidates").number();
  return r;
}

json to_json(const EscapeTrialsResult& t) {
  json j = {{"trials", t.trials},
            {"escapes", t.escapes},
            {"deformable", t.deformable},
            {"trial_ms", t.trial_ms}};
  if (t.deformable) {
    j["deformed_trials"] = t.deformed_trials;
    j["max_strain"] = t.max_strain;
  }
  return j;
}

EscapeTrialsResult escape_trials_from_json(const JsonField& f) {
  EscapeTrialsResult t;
  t.trials = read_int(f.member("trials"));
  t.escapes = read_int(f.member("escapes"));
  t.deformable = f.member("deformable").boolean();
  t.trial_ms = f.member("trial_ms").number();
  if (t.deformable) {
    t.deformed_trials = read_int(f.member("deformed_trials"));
    t.max_strain = f.member("max_strain").number();
  }
  return t;
}

json to_json(const EscapeStageResult& e) {
  json j = {{"method", to_string(e.method)},
            {"seed", e.seed},
            {"configuration", e.configuration},
            {"tet_vertices", e.tet_vertices},
            {"cell_size", e.cell_size},
            {"timing_ms", {{"tetrahedralisation", e.tetrahedralisation_ms}}}};
  if (e.rigid) j["rigid"] = to_json(*e.rigid);
  if (e.deformable) j["deformable"] = to_json(*e.deformable);
  if (e.control_rigid) j["control_rigid"] = to_json(*e.control_rigid);
  if (e.control_deformable) j["control_deformable"] = to_json(*e.control_deformable);
  return j;
}

EscapeStageResult escape_stage_from_json(const JsonField& f) {
  EscapeStageResult e;
  e.method = read_method(f.member("method"));
  e.seed = read_seed(f.member("seed"));
  e.configuration = f.member("configuration").string();
  e.tet_vertices = read_count(f.member("tet_vertices"));
  e.cell_size = f.member("cell_size").number();
  e.tetrahedralisation_ms = f.member("timing_ms").member("tetrahedralisation").number();
  e.rigid = optional_trials(f, "rigid");
  e.deformable = optional_trials(f, "deformable");
  e.control_rigid = optional_trials(f, "control_rigid");
  e.control_deformable = optional_trials(f, "control_deformable");
  return e;
}

json to_json(const PlannerStageResult& p) {
  json configurations = json::array();
  for (const PlannerRunsResult& c : p.configurations) {
    json j = {{"configuration", c.configuration},
              {"verdict", c.verdict ? to_string(*c.verdict) : kOpenedVerdict},
              {"runs", c.runs},
              {"escapes", c.escapes},
              {"failed", c.failed},
              {"median_escape_s", c.median_escape_s},
              {"time_limit", c.time_limit},
              {"max_states", c.max_states}};
    if (!c.refused.empty()) j["refused"] = c.refused;
    configurations.push_back(j);
  }
  return {{"planner", p.planner}, {"configurations", configurations}};
}

PlannerStageResult planner_stage_from_json(const JsonField& f) {
  PlannerStageResult p;
  p.planner = f.member("planner").string();
  for (const JsonField& c : f.member("configurations").elements()) {
    PlannerRunsResult r;
    r.configuration = c.member("configuration").string();
    std::vector<std::string> verdicts = verdict_names();
    verdicts.push_back(kOpenedVerdict);
    const std::string verdict = c.member("verdict").one_of(verdicts);
    if (verdict != kOpenedVerdict) r.verdict = verdict_from_string(verdict);
    r.runs = read_int(c.member("runs"));
    r.escapes = read_int(c.member("escapes"));
    r.failed = read_int(c.member("failed"));
    r.median_escape_s = c.member("median_escape_s").number();
    r.time_limit = c.member("time_limit").number();
    r.max_states = read_seed(c.member("max_states"));
    if (const auto refused = c.optional_member("refused")) r.refused = refused->string();
    p.configurations.push_back(r);
  }
  return p;
}

json to_json(const ImagesStageResult& r) {
  return {{"file", r.file}, {"grippers", r.grippers}};
}

ImagesStageResult images_stage_from_json(const JsonField& f) {
  return {f.member("file").string(), f.member("grippers").boolean()};
}

json to_json(const SceneResult& s) {
  json j = {{"scene", s.scene}, {"index", s.index}, {"file", s.file},
            {"suite", s.suite}, {"seed", s.seed},   {"complete", s.complete}};
  if (s.error) j["error"] = *s.error;
  if (s.intake) j["intake"] = to_json(*s.intake);
  if (s.features) j["features"] = to_json(*s.features);
  if (s.loops) j["loops"] = to_json(*s.loops);
  if (s.synthesis) j["synthesis"] = to_json(*s.synthesis);
  if (s.escape) j["escape"] = to_json(*s.escape);
  if (s.planner) j["planner"] = to_json(*s.planner);
  if (s.images) j["images"] = to_json(*s.images);
  return j;
}

SceneResult scene_result_from_json(const JsonField& f) {
  SceneResult s;
  s.scene = f.member("scene").string();
  s.index = read_count(f.member("index"));
  s.file = f.member("file").string();
  s.suite = f.member("suite").string();
  s.seed = read_seed(f.member("seed"));
  s.complete = f.member("complete").boolean();
  if (const auto error = f.optional_member("error")) s.error = error->string();
  if (const auto intake = f.optional_member("intake")) s.intake = intake_stage_from_json(*intake);
  if (const auto features = f.optional_member("features"))
    s.features = features_stage_from_json(*features);
  if (const auto loops = f.optional_member("loops")) s.loops = loops_stage_from_json(*loops);
  if (const auto synthesis = f.optional_member("synthesis"))
    s.synthesis = synthesis_stage_from_json(*synthesis);
  if (const auto escape = f.optional_member("escape")) s.escape = escape_stage_from_json(*escape);
  if (const auto planner = f.optional_member("planner"))
    s.planner = planner_stage_from_json(*planner);
  if (const auto images = f.optional_member("images")) s.images = images_stage_from_json(*images);
  return s;
}

json merge_details(json typed, const json& details) {
  if (typed.is_object() && details.is_object()) {
    for (auto it = details.begin(); it != details.end(); ++it) {
      const auto own = typed.find(it.key());
      if (own == typed.end())
        typed[it.key()] = *it;
      else
        *own = merge_details(std::move(*own), *it);
    }
  } else if (typed.is_array() && details.is_array() && typed.size() == details.size()) {
    for (std::size_t i = 0; i < typed.size(); ++i)
      typed[i] = merge_details(std::move(typed[i]), details[i]);
  }
  return typed;
}

}  // namespace cagebench::cli
