// `cagebench plan SCENE` (the scene's synthesised cage and its opened control) or `cagebench plan
// OBJECT --boxes BOXES.json | --grippers POSES.json | --loop LOOP.json`: an escape planner in
// SE(3) (OMPL, collision by FCL) looks for a way out of the fixed tools, run after run.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/plan_json.hpp"
#include "cagebench/bench/progress.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/bench/tool_files.hpp"
#include "cagebench/plan/escape_planner.hpp"
#include "cagebench/plan/wires.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <optional>

namespace cagebench::cli::plan_command {
namespace {

struct Options {
  std::string object, boxes, grippers, gripper, loop, neck, fork;
  std::size_t loop_index = 0;
  bool open_gripper = false, core = false, no_control = false, json = false, quiet = false;
  double wire_radius = 0;
  RepairRequest repair;
  std::string planner = "rrtconnect";
  std::optional<std::uint64_t> seed;
  PlanOptions p;
  SceneSynthesisRequest synthesis;  // scene mode
};

// One tool set planned against, with its report.
struct Planned {
  std::string title;
  PlanReport report;
};

PlanReport run_plan(const Options& o, const PlanBody& body, const PlanTools& tools,
                    const std::string& label) {
  Progress progress(static_cast<std::size_t>(o.p.runs), label, o.quiet);
  return plan_escapes(body, tools, o.p, [&](int index, const PlanRun& run) {
    char what[96];
    std::snprintf(what, sizeof what, "run %d: %s in %.3g s", index, to_string(run.outcome).c_str(),
                  run.seconds);
    progress.step(what);
  });
}

void print_report(const Planned& planned) {
  const PlanReport& r = planned.report;
  std::printf("%s: %d / %zu runs escaped", planned.title.c_str(), r.escapes, r.runs.size());
  if (r.failed) std::printf(" (%d runs failed)", r.failed);
  std::printf("\n  %s, %.3g s%s per run, seed %llu, motion checked every %.3g mm\n",
              to_string(r.options.planner).c_str(), r.options.time_limit,
              r.options.max_states
                  ? (" or " + std::to_string(r.options.max_states) + " states").c_str()
                  : "",
              (unsigned long long)r.options.seed, r.step * 1000);
  if (r.escapes) std::printf("  median time to escape %.3g s\n", median_escape_seconds(r));
  std::uint64_t states = 0;
  double seconds = 0;
  for (const PlanRun& run : r.runs) {
    states += run.states_checked;
    seconds += run.seconds;
  }
  if (seconds > 0) std::printf("  %.3g states checked per second\n", states / seconds);
  for (const PlanRun& run : r.runs)
    if (run.outcome == PlanOutcome::kFailed)
      std::printf("  failed: seed %llu: %s\n", (unsigned long long)run.seed, run.failure.c_str());
  for (const PlanRun& run : r.runs)
    if (run.outcome == PlanOutcome::kEscaped)
      std::printf(
          "  escape: seed %llu after %.3g s, path %.4g m and %.3g rad, %zu poses, clearance "
          "%.3g mm\n",
          (unsigned long long)run.seed, run.seconds, run.path_length, run.path_rotation,
          run.path.size(), run.min_clearance * 1000);
}

// The body planned for: the object's surface, or with --core its kept rigid core.
PlanBody plan_body(const Options& o, const ObjectInput& object,
                   const std::vector<KeptFeature>& features) {
  PlanBody body;
  if (!o.core) {
    body.surface = object.mesh;
    return body;
  }
  if (features.empty())
    throw InputError(
        "plan: --core needs the kept feature: a scene with a neck or double fork "
        "caged, or --neck / --fork");
  return core_body(features);
}

int print_all(const Options& o, nlohmann::json j, const std::vector<Planned>& planned,
              const std::vector<std::string>& keys) {
  for (std::size_t i = 0; i < planned.size(); ++i) j[keys[i]] = to_json(planned[i].report);
  if (o.json)
    std::cout << j.dump(2) << '\n';
  else
    for (const Planned& p : planned) print_report(p);
  return kExitOk;
}

// `plan SCENE`: the scene's cage synthesised, then planning against it and against it opened.
int run_scene(const Options& o, const ObjectInput& object) {
  const GripperModel model =
      load_gripper(o.gripper.empty() ? scene_gripper_path(*object.scene) : o.gripper);
  const SceneSynthesis synthesis =
      synthesize_scene(*object.scene, object.mesh, model, scene_synthesis_options(o.synthesis));
  const EscapeConfiguration config = escape_configuration(synthesis);
  nlohmann::json j = {{"object", object.name}};
  j["configuration"] = configuration_name(config);
  if (config.certificate) {
    j["verdict"] = to_string(config.certificate->verdict);
    j["theorem"] = to_string(config.certificate->theorem);
  }
  if (!o.json)
    std::printf("%s: %s method, %d hand(s); %s\n", object.name.c_str(),
                to_string(synthesis.method).c_str(), synthesis.hands,
                j["configuration"].get<std::string>().c_str());
  if (config.poses.empty()) {
    if (o.json)
      std::cout << j.dump(2) << '\n';
    else
      std::printf("  nothing to plan against: %s\n", nothing_to_test_reason(synthesis).c_str());
    return kExitNoResult;
  }
  const PlanBody body = plan_body(
      o, object, config.feature ? kept_features(*config.feature) : std::vector<KeptFeature>{});
  PlanTools tools;
  tools.boxes = gripper_obstacles(model, config.poses);
  std::vector<Planned> planned;
  std::vector<std::string> keys = {"caged"};
  const std::string what = config.certified ? "certified cage" : "uncertified configuration";
  planned.push_back({what + (o.core ? " (rigid core)" : ""), run_plan(o, body, tools, what)});
  if (!o.no_control) {
    PlanTools open;
    open.boxes = gripper_obstacles(model, released(model, config.poses));
    planned.push_back({config.poses.size() == 1 ? "gripper opened (control)"
                                                : "first gripper opened, the others let go "
                                                  "(control)",
                       run_plan(o, body, open, "opened control")});
    keys.push_back("opened");
  }
  return print_all(o, j, planned, keys);
}

// `plan OBJECT --boxes/--grippers/--loop`: the tools as given.
int run_files(const Options& o, const ObjectInput& object) {
  const PlanBody body = plan_body(o, object, kept_features_from_files(o.neck, o.fork));
  PlanTools tools, open;
  nlohmann::json j = {{"object", object.name}};
  std::optional<GripperModel> model;
  if (!o.grippers.empty()) {
    model = load_gripper(o.gripper.empty() ? default_gripper_path() : o.gripper);
    const std::vector<GripperPose> poses =
        poses_from_json(read_json_file(o.grippers), *model, o.grippers);
    tools.boxes = gripper_obstacles(*model, poses);
    if (o.open_gripper) open.boxes = gripper_obstacles(*model, opened(*model, poses));
  } else if (!o.boxes.empty()) {
    tools.boxes = boxes_from_json(read_json_file(o.boxes), o.boxes);
  } else {
    const Loop loop = loop_from_json(read_json_file(o.loop), o.loop, o.loop_index);
    const WireTools wires = wire_tools(loop, object.mesh, o.wire_radius);
    tools.wires = wires.wires;
    j["wire_radius"] = wires.radius;
    j["wire_offset"] = wires.largest_offset;
    if (!o.json && wires.largest_offset > 0)
      std::printf(
          "wire of radius %.3g mm; parts of the loop moved out by up to %.3g mm to start "
          "clear of the surface\n",
          wires.radius * 1000, wires.largest_offset * 1000);
  }
  std::vector<Planned> planned;
  std::vector<std::string> keys = {"caged"};
  planned.push_back({std::string("tools as given") + (o.core ? " (rigid core)" : ""),
                     run_plan(o, body, tools, "tools as given")});
  if (o.open_gripper && !o.no_control) {
    planned.push_back({"grippers opened (control)", run_plan(o, body, open, "opened control")});
    keys.push_back("opened");
  }
  return print_all(o, j, planned, keys);
}

const CommandRegistration registration{Command{
    "plan",
    "Escape planning in SE(3) (OMPL, collision by FCL): the scene's synthesised cage (or given "
    "tools) fixed, a planner looks for a way out; opened-gripper control.",
    65, [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object,
                     "Scene (*.json: its cage is synthesised) or mesh file with --boxes, "
                     "--grippers or --loop")
          ->required();
      auto* boxes = app.add_option("--boxes", o->boxes, "Caging tools: boxes JSON (docs/cli.md)");
      auto* grippers = app.add_option("--grippers", o->grippers,
                                      "Caging tools: gripper poses JSON (docs/cli.md)")
                           ->excludes(boxes);
      app.add_option("--loop", o->loop,
                     "Caging tool: a loop (JSON of a loop, or a report with loops), its tool "
                     "curves made wires (its gaps stay open)")
          ->excludes(boxes)
          ->excludes(grippers);
      app.add_option("--loop-index", o->loop_index,
                     "Which loop of a report with several (default 0 = the first)")
          ->transform(integer_in(kIndexRange));
      app.add_option("--wire-radius", o->wire_radius,
                     "With --loop: the wire's radius (m; 0 = default: the object's bounding-box "
                     "diagonal / 200)")
          ->check(number_in(kLengthOrZero));
      app.add_option("--gripper", o->gripper,
                     "Gripper description (JSON) or URDF annotation (default: the scene's "
                     "gripper, else the PR2)");
      app.add_flag("--open-gripper", o->open_gripper,
                   "Control: plan again with every gripper opened to its widest (phi max)")
          ->needs(grippers);
      app.add_flag("--core", o->core,
                   "Plan for the kept rigid core only (the neck's tube and end balls, the fork "
                   "paths' tubes: Theorems 1 and 2's deformable claim)");
      app.add_option("--neck", o->neck, "With --core: the neck JSON whose core is planned for");
      app.add_option("--fork", o->fork, "With --core: the double fork JSON");
      app.add_flag("--no-control", o->no_control, "Skip the opened-gripper control");
      app.add_option("--planner", o->planner,
                     "rrtconnect (default), bitrrt, kpiece, prm (OMPL's LazyPRM) or bitstar")
          ->check(CLI::IsMember(planner_names()));
      app.add_option("--time", o->p.time_limit, "Planning time per run (s, default 10)")
          ->check(number_in(closed_range(1e-3, 3600)));
      app.add_option("--states", o->p.max_states,
                     "A run also stops after this many collision queries (default 0: no bound); "
                     "a run stopped by it ends alike on every machine")
          ->transform(integer_in({0, std::uint64_t(1) << 50, std::nullopt}));
      app.add_option("--runs", o->p.runs, "Independent runs, run in parallel (default 20)")
          ->transform(integer_in(kCountRange));
      app.add_option("--seed", o->seed,
                     "Seed (run i uses a seed mixed from it and i); default: the scene's seed, "
                     "else 1")
          ->transform(integer_in(kSeedRange));
      app.add_option("--step", o->p.step,
                     "Longest move of any object point between checked poses (m; 0 = default: "
                     "half the thinnest tool, at most the object's radius / 20)")
          ->check(number_in(kLengthOrZero));
      add_scene_synthesis_options(app, o->synthesis);
      add_repair_options(app, o->repair);
      app.add_flag("--quiet", o->quiet, "No progress output");
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o, &app]() {
        const bool files = !o->boxes.empty() || !o->grippers.empty() || !o->loop.empty();
        if (!files) {
          for (const char* name : {"--neck", "--fork", "--loop-index"})
            if (app.count(name) > 0)
              throw InputError(std::string("plan: ") + name +
                               " is for tools given with --boxes, --grippers or --loop; a "
                               "scene's cage and kept feature come from its synthesis");
        } else if (scene_synthesis_options_given(app)) {
          throw InputError(
              "plan: --method, --hands, --synth-seed and --tries synthesise a scene's cage; not "
              "with --boxes, --grippers or --loop");
        }
        const ObjectInput object = load_object_argument(o->object, o->repair);
        if (!files && !object.scene)
          throw InputError(
              "plan: give a scene, or the caging tools with --boxes, --grippers or --loop");
        if ((!o->neck.empty() || !o->fork.empty()) && !o->core)
          throw InputError("plan: --neck and --fork give the core planned for with --core");
        o->p.planner = planner_kind_from_string(o->planner);
        o->p.seed = o->seed ? *o->seed : (files || !object.scene ? 1 : object.scene->seed);
        if (!o->json) print_intake(object);
        return files ? run_files(*o, object) : run_scene(*o, object);
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::plan_command
