#include "cagebench/bench/pipeline.hpp"

#include <nlohmann/json.hpp>
#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/plan_json.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/bench/stage_results.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/plan/escape_planner.hpp"
#include "cagebench/plan/wires.hpp"
#include "cagebench/render/render.hpp"
#include "cagebench/sim/escape.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>

namespace cagebench::cli {
namespace {

using nlohmann::json;
void features_stage(PipelineState& state, int repeat, json& result) {
  const FeatureOptions options = scene_feature_options(state.scene);
  std::vector<double> tet_ms, necks_ms, skeleton_ms, forks_ms;
  for (int r = 0; r < std::max(1, repeat); ++r) {
    StageTimes times;
    FeatureAnalysis a = detect_features(state.mesh, options, times.listener());
    if (a.necks) {
      tet_ms.push_back(times.ms(Stage::kTetrahedralisation));
      necks_ms.push_back(times.ms(Stage::kDistanceField) + times.ms(Stage::kNeckSearch));
    }
    if (a.forks) {
      skeleton_ms.push_back(times.ms(Stage::kSkeleton));
      forks_ms.push_back(times.ms(Stage::kForkSearch));
    }
    if (r == 0) state.features = std::move(a);
  }
  const FeatureAnalysis& a = *state.features;
  FeaturesStageResult f;
  f.surface_vertices = state.mesh.vertices.size();
  f.surface_faces = state.mesh.faces.size();
  if (a.necks) {
    NeckStageResult necks;
    necks.necks = a.necks->necks;
    necks.tet_vertices = a.necks->tet_vertices;
    necks.min_d = a.necks->min_d;
    necks.tetrahedralisation_ms = median(tet_ms);
    necks.necks_ms = median(necks_ms);
    f.necks = std::move(necks);
  }
  if (a.forks) {
    ForkStageResult forks;
    forks.forks = a.forks->forks;
    forks.skeleton_vertices = a.forks->skeleton.vertices.size();
    forks.skeleton_ms = median(skeleton_ms);
    forks.forks_ms = median(forks_ms);
    f.forks = std::move(forks);
  }
  if (state.scene.features.handles) {
    std::vector<double> handles_ms;
    for (int r = 0; r < std::max(1, repeat); ++r) {
      const Stopwatch watch;
      HandleAnalysis h = find_handles(state.mesh);
      handles_ms.push_back(watch.elapsed_ms());
      if (r == 0) state.handles = std::move(h);
    }
    f.handles = handle_stage_result(*state.handles);
    f.handles->handles_ms = median(handles_ms);
  }
  result["features"] = to_json(f);
}

void loops_stage(PipelineState& state, int repeat, json& result) {
  if (!state.features) throw InputError(state.scene.name + ": stage loops needs stage features");
  const SurfaceGraph graph(state.mesh);
  const SurfaceQueries surface(state.mesh);
  const FeatureAnalysis& a = *state.features;
  LoopsStageResult loops;
  json certificates = json::array();  // every number of each loop's certificate
  auto run = [&](FeatureKind kind, std::size_t index, auto&& make) {
    std::vector<double> ms;
    FeatureLoop loop;
    for (int r = 0; r < std::max(1, repeat); ++r) {
      const Stopwatch watch;
      FeatureLoop l = make();
      ms.push_back(watch.elapsed_ms());
      if (r == 0) loop = std::move(l);
    }
    LoopStageEntry entry;
    entry.kind = kind;
    entry.feature_index = index;
    entry.found = loop.found;
    entry.length = loop.length;
    entry.candidates = loop.candidates;
    entry.certificate = certificate_summary(loop.certificate);
    entry.timing_ms = median(ms);
    if (!loop.found) entry.reason = loop.reason;
    if (!loop.loop.tools.empty()) entry.loop = loop.loop;
    loops.loops.push_back(std::move(entry));
    certificates.push_back({{"certificate", to_json(loop.certificate)}});
    state.feature_of_loop.push_back({kind, index});
    state.loops.push_back(std::move(loop));
  };
  if (a.necks)
    for (std::size_t i = 0; i < a.necks->necks.size(); ++i)
      run(FeatureKind::kNeck, i, [&] {
        // A disc-ended neck's loop grows around the middle of its narrow part,
        // not where its path is nearest the surface (in a thin wide part).
        CagingLoopOptions options;
        const NeckDetail& detail = a.necks->details[i];
        if (detail.disc_ended) options.start = detail.narrow_point;
        return neck_caging_loop(graph, surface, a.necks->necks[i], options);
      });
  if (a.forks)
    for (std::size_t i = 0; i < a.forks->forks.size(); ++i)
      run(FeatureKind::kDoubleFork, i,
          [&] { return fork_caging_loop(graph, surface, a.forks->forks[i]); });
  result["loops"] = merge_details(to_json(loops), {{"loops", certificates}});
}

const Suite& suite_of(const PipelineState& state) {
  static const Suite defaults;
  return state.suite ? *state.suite : defaults;
}

bool listed(const std::vector<std::string>& stages, const std::string& stage) {
  return std::find(stages.begin(), stages.end(), stage) != stages.end();
}

// The hands the synthesis stage tries on the scene, in order: the suite's synthesis.grippers
// (hands 0: the scene's hand count), else the scene's grippers; each description and hand count
// once.
std::vector<SceneGripper> synthesis_grippers(const PipelineState& state) {
  const std::vector<SceneGripper>& suite = suite_of(state).synthesis.grippers;
  const std::vector<SceneGripper>& listed = suite.empty() ? state.scene.grippers : suite;
  const int scene_hands = state.scene.grippers.empty() ? 1 : state.scene.grippers.front().hands;
  std::vector<SceneGripper> out;
  for (SceneGripper g : listed) {
    if (g.hands == 0) g.hands = scene_hands;
    const bool seen = std::any_of(out.begin(), out.end(), [&](const SceneGripper& o) {
      return o.hands == g.hands && scene_gripper_path(o) == scene_gripper_path(g);
    });
    if (!seen) out.push_back(g);
  }
  if (out.empty()) out.push_back(SceneGripper{});
  return out;
}

// One synthesis method with one hand over the suite's seeds: success rate, attempts, time per
// cage (medians), and the certificate of the first caged seed. `primary` receives that run (else
// the first), `details` its poses, and when caged its loop and every number of its certificate.
SynthesisMethodResult synthesis_method(const PipelineState& state, const GripperModel& model,
                                       const SceneGripper& gripper,
                                       const std::vector<CagingFeature>& candidates,
                                       SynthesisMethod method, int repeat, SceneSynthesis& primary,
                                       json& details) {
  const SuiteSynthesisOptions& o = suite_of(state).synthesis;
  std::vector<double> cage_ms, attempts;
  SynthesisMethodResult m;
  int caged = 0;
  bool have_primary = false;
  for (int k = 0; k < o.seeds; ++k) {
    SceneSynthesisOptions options;
    options.method = method;
    options.seed = static_cast<std::int64_t>(state.scene.seed) + k;
    options.tries_per_edge = o.tries_per_edge;
    options.time_limit = o.time_limit;
    options.max_attempts = o.max_attempts;
    options.hands = gripper.hands;
    std::vector<double> ms;
    SceneSynthesis run;
    for (int r = 0; r < std::max(1, repeat); ++r) {
      SceneSynthesis s = synthesize_features(state.scene, state.mesh, model, candidates, options);
      ms.push_back(s.synthesis_ms);
      if (r == 0) run = std::move(s);
    }
    const SynthesisResult& result = run.synthesis.result;
    SynthesisSeedResult seed;
    seed.seed = run.seed;
    seed.caged = result.caged;
    seed.attempts = result.attempts.size();
    seed.timing_ms = median(ms);
    seed.stop = result.stop;
    if (result.caged) {
      ++caged;
      cage_ms.push_back(median(ms));
      seed.theorem = run.synthesis.certificate.theorem;
    }
    attempts.push_back(static_cast<double>(result.attempts.size()));
    m.seeds.push_back(seed);
    if (!have_primary && (result.caged || k == 0)) {
      have_primary = result.caged;
      primary = std::move(run);
    }
  }
  const SynthesisResult& result = primary.synthesis.result;
  m.method = method;
  m.gripper = scene_gripper_label(gripper);
  m.hands = primary.hands;
  m.candidates = candidates.size();
  m.caged_seeds = caged;
  m.success_rate = static_cast<double>(caged) / o.seeds;
  m.attempts = static_cast<std::int64_t>(median(attempts));
  if (!cage_ms.empty()) m.time_per_cage_ms = median(cage_ms);
  if (const CagingFeature* feature = primary.feature()) {
    m.handle = is_handle(*feature);
    if (!m.handle) m.feature = feature_kind(*feature);
  }
  m.seed = primary.seed;
  m.caged = result.caged;
  if (!result.caged) {
    m.failure_reason = main_failure_reason(primary.synthesis);
    const std::string closest = closest_margins_text(primary.synthesis);
    if (!closest.empty()) m.failure_reason += "; " + closest;
  }
  const auto& checks = primary.synthesis.cageability;
  m.ruled_out =
      !result.caged && result.attempts.empty() && !checks.empty() &&
      std::all_of(checks.begin(), checks.end(), [](const Cageability& c) { return c.ruled_out(); });
  const json full = to_json(model, primary);
  details = {{"poses", full["poses"]}};
  if (result.caged) {
    m.certificate = certificate_summary(primary.synthesis.certificate);
    m.penetration_mm = 1000 * result.attempts.back().penetration;
    details["loop"] = full["loop"];
    details["certificate"] = full["certificate"];
  }
  return m;
}

void synthesis_stage(PipelineState& state, int repeat, json& result) {
  const SuiteSynthesisOptions& o = suite_of(state).synthesis;
  if (!stage_runs_on(o.scenes, state.scene.name)) return;
  SynthesisStageResult synthesis;
  synthesis.candidates_from_features = state.features.has_value();
  json method_details = json::array();
  // Candidates depend on the hand only through the search's fork threshold: detected once per
  // threshold.
  std::vector<std::pair<double, std::vector<CagingFeature>>> detected;
  // Every hand with every method; the stages after this one test the best run (the first caged,
  // else the first), with its hand.
  for (const SceneGripper& gripper : synthesis_grippers(state)) {
    const std::string path = scene_gripper_path(gripper);
    GripperModel model = load_gripper(path);
    const FeatureSearch search = scene_feature_search(state.scene, model);
    // The candidates come from the features stage when it ran (its time is the features
    // stage's); the synthesis time below never includes feature detection.
    const Stopwatch candidates_watch;
    std::vector<CagingFeature> candidates;
    if (state.features) {
      // Handles first, as detect_caging_features orders them.
      if (search.handles && state.handles) candidates = handle_candidates(*state.handles);
      const std::vector<CagingFeature> others = caging_candidates(*state.features, search);
      candidates.insert(candidates.end(), others.begin(), others.end());
    } else {
      auto known = std::find_if(detected.begin(), detected.end(),
                                [&](const auto& d) { return d.first == search.fork_min_d; });
      if (known == detected.end()) {
        detected.emplace_back(search.fork_min_d, detect_caging_features(state.mesh, search));
        known = detected.end() - 1;
      }
      candidates = known->second;
    }
    synthesis.candidates_ms += candidates_watch.elapsed_ms();
    for (const SynthesisMethod method : o.methods) {
      SceneSynthesis primary;
      json details;
      synthesis.methods.push_back(
          synthesis_method(state, model, gripper, candidates, method, repeat, primary, details));
      method_details.push_back(details);
      const bool better = !state.synthesis || (!state.synthesis->synthesis.result.caged &&
                                               primary.synthesis.result.caged);
      if (better) {
        state.synthesis = std::move(primary);
        state.gripper = model;
        state.gripper_visuals = load_gripper_visuals(path);
      }
    }
  }
  result["synthesis"] = merge_details(to_json(synthesis), {{"methods", method_details}});
}

// Whether a stage that tests the synthesis (escape, planner) runs on this scene: the stage's scene
// list names it and it has a synthesis. Throws InputError when the suite has no synthesis stage.
bool runs_on_synthesis(const PipelineState& state, const std::vector<std::string>& scenes,
                       const std::string& stage) {
  if (!stage_runs_on(scenes, state.scene.name)) return false;
  if (state.synthesis) return true;
  if (state.suite && listed(suite_of(state).stages, "synthesis")) return false;  // not one
  throw InputError(state.scene.name + ": stage " + stage + " needs stage synthesis");
}

// The numbers of `run` the escape table shows.
EscapeTrialsResult escape_trials_result(const TimedEscapeReport& run) {
  const EscapeReport& report = run.report;
  EscapeTrialsResult t;
  t.trials = report.trials;
  t.escapes = report.escapes;
  t.deformable = report.deformable;
  t.trial_ms = report.trials > 0 ? run.wall_ms() / report.trials : 0.0;
  t.deformed_trials = report.deformed_trials;
  t.max_strain = report.max_strain;
  return t;
}

void escape_stage(PipelineState& state, int, json& result) {
  const SuiteEscapeOptions& o = suite_of(state).escape;
  if (!runs_on_synthesis(state, o.scenes, "escape")) return;
  TetOptions tet_options;
  tet_options.cell_size = escape_cell_size(state.mesh, false, o.cell_size);
  const Stopwatch tet_watch;
  const TetMesh tet_mesh = tetrahedralize(state.mesh, tet_options);
  const double tet_ms = tet_watch.elapsed_ms();
  const TetMesh tets{tet_mesh.vertices, tet_mesh.tets, {}, {}};
  // The deformable trials' soft body, meshed coarser (escape_cell_size).
  TetMesh soft_tets;
  if (o.deformable_trials > 0) {
    TetOptions soft_options;
    soft_options.cell_size = escape_cell_size(state.mesh, true, o.cell_size);
    const TetMesh soft_mesh = tetrahedralize(state.mesh, soft_options);
    soft_tets = TetMesh{soft_mesh.vertices, soft_mesh.tets, {}, {}};
  }
  const SceneSynthesis& s = *state.synthesis;
  EscapeStageResult e;
  e.method = s.method;
  e.seed = state.scene.seed;
  e.configuration = s.synthesis.result.caged ? "certified cage" : "last verified attempt";
  e.tet_vertices = tets.vertices.size();
  e.cell_size = tet_options.cell_size;
  e.tetrahedralisation_ms = tet_ms;
  const EscapeSetup setup = synthesis_escape_setup(state.mesh, tets, *state.gripper, s, false);
  if (setup.obstacles.empty()) {
    e.configuration = "none";
    result["escape"] = to_json(e);
    return;
  }
  EscapeOptions options;
  options.trials = o.trials;
  options.seed = state.scene.seed;
  options.sim_time = o.sim_time;
  json reports = json::object();  // every number of each set of trials, by the part's name
  auto run = [&](const EscapeSetup& set_up, bool deformable, const char* part) {
    EscapeOptions opt = options;
    opt.deformable = deformable;
    if (deformable) opt.trials = o.deformable_trials;
    EscapeSetup soft_set_up;
    if (deformable) {
      soft_set_up = set_up;
      soft_set_up.tets = soft_tets;
    }
    const TimedEscapeReport run = run_timed_escape_trials(deformable ? soft_set_up : set_up, opt);
    reports[part] = to_json(run);
    return escape_trials_result(run);
  };
  e.rigid = run(setup, false, "rigid");
  if (o.deformable_trials > 0) e.deformable = run(setup, true, "deformable");
  if (o.control) {
    const EscapeSetup open = synthesis_escape_setup(state.mesh, tets, *state.gripper, s, true);
    e.control_rigid = run(open, false, "control_rigid");
    if (o.deformable_trials > 0) e.control_deformable = run(open, true, "control_deformable");
  }
  result["escape"] = merge_details(to_json(e), reports);
}

// Planner runs on the object among the tools `make_tools` gives, summarised; a start in collision
// (or a loop that cannot be made a wire) is recorded, not raised: a refused attempt may penetrate
// the object within the synthesis' tolerance.
PlannerRunsResult planner_runs(const PipelineState& state,
                               const std::function<PlanTools()>& make_tools,
                               const PlanOptions& options, const std::string& configuration,
                               std::optional<Verdict> verdict, json& details) {
  PlannerRunsResult r;
  r.configuration = configuration;
  r.verdict = verdict;
  r.time_limit = options.time_limit;
  r.max_states = options.max_states;
  PlanBody body;
  body.surface = state.mesh;
  try {
    const PlanReport report = plan_escapes(body, make_tools(), options);
    r.runs = options.runs;
    r.escapes = report.escapes;
    r.failed = report.failed;
    r.median_escape_s = median_escape_seconds(report);
    details.push_back(to_json(report, false));
  } catch (const InputError& e) {
    r.refused = e.what();
    details.push_back(json::object());
  }
  return r;
}

// The synthesis' configuration, its opened control and a sample of the refused attempts.
void plan_synthesis(const PipelineState& state, const SuitePlannerOptions& o,
                    const PlanOptions& options, const PlanOptions& quick, PlannerStageResult& p,
                    json& details) {
  const SceneSynthesis& s = *state.synthesis;
  const EscapeConfiguration c = escape_configuration(s);
  if (c.poses.empty()) return;
  const auto grippers = [&](const std::vector<GripperPose>& poses) {
    return [&state, poses] {
      PlanTools tools;
      tools.boxes = gripper_obstacles(*state.gripper, poses);
      return tools;
    };
  };
  p.configurations.push_back(planner_runs(state, grippers(c.poses), options,
                                          c.certified ? "certified cage" : "last verified attempt",
                                          c.certificate->verdict, details));
  if (o.control)
    p.configurations.push_back(planner_runs(state, grippers(released(*state.gripper, c.poses)),
                                            options, "opened control", std::nullopt, details));
  // The refused attempts, evenly spaced among them (the tested one left out).
  std::vector<std::size_t> refused;
  const auto& attempts = s.synthesis.result.attempts;
  for (std::size_t i = 0; i < attempts.size(); ++i)
    if (attempts[i].outcome == AttemptOutcome::kNotVerified && !attempts[i].poses.empty() &&
        static_cast<int>(i) != c.attempt)
      refused.push_back(i);
  const std::size_t sample = std::min<std::size_t>(refused.size(), o.undecided);
  for (std::size_t k = 0; k < sample; ++k) {
    const std::size_t i = refused[k * refused.size() / sample];
    p.configurations.push_back(planner_runs(state, grippers(attempts[i].poses), quick,
                                            "attempt " + std::to_string(i), Verdict::kUndecided,
                                            details));
  }
}

// The loops stage's surface loops as wires, one per feature kind: the loop the tables show (the
// first verified one of necks, of double forks; else the first candidate). A verified loop runs
// with the full budget, with its opened control (half of it left out); a candidate (undecided)
// with the undecided budget.
void plan_loops(const PipelineState& state, const SuitePlannerOptions& o,
                const PlanOptions& options, const PlanOptions& quick, PlannerStageResult& p,
                json& details) {
  for (const FeatureKind kind : {FeatureKind::kNeck, FeatureKind::kDoubleFork}) {
    std::optional<std::size_t> shown;
    for (std::size_t i = 0; i < state.loops.size(); ++i) {
      if (state.feature_of_loop[i].kind != kind || state.loops[i].loop.tools.empty()) continue;
      if (!shown || (state.loops[i].found && !state.loops[*shown].found)) shown = i;
      if (state.loops[*shown].found) break;
    }
    if (!shown) continue;
    const FeatureLoop& l = state.loops[*shown];
    const FeatureIndex& f = state.feature_of_loop[*shown];
    const std::string name = "loop around " + to_string(f.kind) + " " + std::to_string(f.index);
    const auto wire = [&state](const Loop& loop) {
      return [&state, loop] {
        PlanTools tools;
        tools.wires = wire_tools(loop, state.mesh).wires;
        return tools;
      };
    };
    const bool caged = l.found && l.certificate.verdict == Verdict::kCaged;
    p.configurations.push_back(planner_runs(state, wire(l.loop), caged ? options : quick, name,
                                            l.certificate.verdict, details));
    if (caged && o.control)
      p.configurations.push_back(planner_runs(state, wire(opened_loop(l.loop)), quick,
                                              "opened " + name, std::nullopt, details));
  }
}

void planner_stage(PipelineState& state, int, json& result) {
  const SuitePlannerOptions& o = suite_of(state).planner;
  if (!o.loops && !runs_on_synthesis(state, o.scenes, "planner")) return;
  if (!stage_runs_on(o.scenes, state.scene.name)) return;
  PlanOptions options;
  options.planner = planner_kind_from_string(o.planner);
  options.runs = o.runs;
  options.time_limit = o.time;
  options.max_states = o.states;
  options.seed = state.scene.seed;
  PlanOptions quick = options;
  quick.runs = o.undecided_runs;
  quick.time_limit = o.undecided_time;
  quick.max_states = o.undecided_states;
  PlannerStageResult p;
  p.planner = o.planner;
  json details = json::array();
  if (state.synthesis) plan_synthesis(state, o, options, quick, p, details);
  if (o.loops) plan_loops(state, o, options, quick, p, details);
  result["planner"] = merge_details(to_json(p), {{"configurations", details}});
}

void images_stage(PipelineState& state, int, json& result) {
  using namespace cagebench::render;
  RenderScene scene;
  scene.object = state.mesh;
  ResultCaption caption;
  caption.object = state.scene.name;
  const bool synthesis_drawn =
      state.synthesis &&
      draw_synthesis(scene, caption, *state.gripper, *state.synthesis, state.gripper_visuals);
  const CagingFeature* caged = synthesis_drawn ? state.synthesis->feature() : nullptr;
  if (state.features) {
    if (state.features->necks && !(caged && std::holds_alternative<Neck>(*caged)))
      for (const Neck& n : state.features->necks->necks) add_neck(scene, n);
    if (state.features->forks && !state.features->forks->forks.empty() && !caged) {
      // The fork whose loop verified, else the widest.
      std::size_t shown = 0;
      for (std::size_t i = 0; i < state.loops.size(); ++i)
        if (state.loops[i].found && state.feature_of_loop[i].kind == FeatureKind::kDoubleFork) {
          shown = state.feature_of_loop[i].index;
          break;
        }
      add_fork(scene, state.features->forks->forks.at(shown));
    }
  }
  // The holes, unless the synthesis drew the one it caged.
  if (state.handles && !(caged && is_handle(*caged)))
    for (const InteriorLoop& h : state.handles->interior)
      if (h.inside && h.surface_loop < state.handles->loops.size())
        add_handle(scene, h.points, state.handles->loops[h.surface_loop].points);
  for (const FeatureLoop& l : state.loops)
    if (!l.loop.tools.empty() && l.found) add_loop(scene, l.loop, LoopKind::kSurface);
  if (!synthesis_drawn) {
    for (const FeatureLoop& l : state.loops)
      if (l.found) {
        caption.verdict = to_string(l.certificate.verdict);
        caption.theorem = to_string(l.certificate.theorem);
        caption.d = l.certificate.d;
        caption.epsilon = l.certificate.epsilon;
        caption.diam_s = l.certificate.diam_S;
        break;
      }
    if (caption.verdict.empty() && !state.loops.empty())
      caption.verdict = to_string(Verdict::kUndecided);
  }
  scene.caption = caption_lines(caption);
  RenderOptions options;
  options.width = 1024;
  options.height = 768;
  options.views = 2;
  const std::string relative = "images/" + state.scene.name + ".png";
  const std::string path = state.out_dir + "/" + relative;
  require_inside_folder(path, state.out_dir);
  write_png(path, render_scene(scene, options));
  ImagesStageResult images;
  images.file = relative;
  images.grippers = synthesis_drawn;
  result["images"] = to_json(images);
}

}  // namespace

bool draw_synthesis(render::RenderScene& scene, render::ResultCaption& caption,
                    const GripperModel& model, const SceneSynthesis& synthesis,
                    const std::vector<LinkMesh>& visuals) {
  const EscapeConfiguration c = escape_configuration(synthesis);
  if (c.poses.empty() || !c.certificate) return false;
  for (const GripperPose& pose : c.poses) render::add_gripper(scene, model, pose, visuals);
  const Loop loop = c.certified           ? synthesis.synthesis.result.loop
                    : c.poses.size() == 1 ? caging_loop(model, c.poses[0])
                                          : two_hand_loop(model, c.poses[0], c.poses[1]);
  render::add_loop(scene, loop, render::LoopKind::kCaging);
  if (const Neck* neck = c.feature ? std::get_if<Neck>(c.feature) : nullptr)
    render::add_neck(scene, *neck);
  else if (const auto* handle = c.feature ? std::get_if<HandleFeature>(c.feature) : nullptr)
    render::add_handle(scene, handle->interior.points, handle->surface.points);
  else if (c.feature)
    render::add_fork(scene, std::get<DoubleFork>(*c.feature));
  caption.verdict = c.certified ? to_string(c.certificate->verdict) : "not caged";
  caption.theorem = to_string(c.certificate->theorem);
  if (!c.certificate->is_handle()) {  // a handle certificate asks for no d and no S(l)
    caption.d = c.certificate->d;
    caption.diam_s = c.certificate->diam_S;
  }
  caption.epsilon = c.certificate->epsilon;
  caption.gap = c.certificate->gap;
  if (c.certificate->augmented) caption.gap_reach = c.certificate->gap_reach;
  caption.object += " (" + to_string(synthesis.method) + " synthesis, " +
                    std::to_string(c.poses.size()) + (c.poses.size() == 1 ? " hand" : " hands") +
                    ", seed " + std::to_string(synthesis.seed) + ")";
  return true;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[(values.size() - 1) / 2];
}

PipelineState make_pipeline_state(const Scene& scene, const std::string& out_dir,
                                  const Suite* suite) {
  PipelineState state;
  state.suite = suite;
  state.scene = scene;
  SceneObjectMesh object = scene_object(scene);
  state.mesh = std::move(object.mesh);
  state.intake = std::move(object.intake);
  require_solid_surface(analyze_mesh(state.mesh), scene.file.empty() ? scene.name : scene.file);
  state.out_dir = out_dir;
  return state;
}

std::map<std::string, StageFunction> pipeline_stages() {
  return {{"features", features_stage}, {"loops", loops_stage},     {"synthesis", synthesis_stage},
          {"escape", escape_stage},     {"planner", planner_stage}, {"images", images_stage}};
}

}  // namespace cagebench::cli
