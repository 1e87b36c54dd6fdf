// `cagebench escape SCENE` (the scene's cage synthesised, certified or not) or `cagebench escape
// OBJECT --boxes BOXES.json --loop LOOP.json` / `--grippers POSES.json` / `--wire LOOP.json`:
// escape trials in Bullet with the caging tools held fixed, and the same trials with the tools
// opened (a control).

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/bench/tool_files.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/plan/wires.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/escape.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>

namespace cagebench::cli::escape_command {
namespace {

double per_trial(double total, int trials) {
  return trials > 0 ? total / trials : 0.0;
}

void print_report(const std::string& title, const TimedEscapeReport& run) {
  const EscapeReport& r = run.report;
  std::printf("%s: %d / %d escapes", title.c_str(), r.escapes, r.trials);
  if (r.unstable) std::printf(" (%d unstable trials discarded)", r.unstable);
  if (r.initial_overlap)
    std::printf("\n  warning: %d surface vertices start inside the tools", r.initial_overlap);
  std::printf("\n  %s object, mass %.4g kg, size %.4g m, escape threshold %.4g m\n",
              r.deformable ? "deformable" : "rigid", r.mass, r.object_size, r.threshold);
  const int counted = r.trials - r.unstable;
  std::printf(
      "  largest distance from the loop %.4g m; per trial simulated %.3g s in %.3g s wall "
      "(%.3g x)\n",
      r.max_distance, per_trial(r.sim_time, counted), per_trial(run.wall_ms() / 1000, counted),
      run.sim_to_wall());
  if (r.deformable) {
    std::printf("  %d of %d trials reached the minimum strain (largest strain %.3g)",
                r.deformed_trials, r.trials, r.max_strain);
    if (r.escapes) std::printf("; %d escapes kept the feature", r.escapes_keeping_feature);
    std::printf("\n");
    if (r.initial_wide_part > 0)
      std::printf("  smallest wide-part size %.4g m (%.4g m at rest)\n", r.min_wide_part,
                  r.initial_wide_part);
    if (r.deformed_trials < r.trials)
      std::printf("  trials below the minimum strain do not count as deformable trials\n");
  }
  for (const TrialResult& t : r.results)
    if (t.escaped)
      std::printf("  escape: seed %llu at %.3g s\n", (unsigned long long)t.seed, t.sim_time);
}

// The time step Bullet is run at, at most (the trials' contact handling needs it).
constexpr double kLargestTimeStep = 1.0 / 480.0;
// A trial seed is mixed to any 64-bit value (`--replay` takes what a report prints).
const IntegerRange kTrialSeedRange{0, std::numeric_limits<std::uint64_t>::max(), std::nullopt};

struct Options {
  std::string object, boxes, open_boxes, loop, neck, fork, grippers, gripper, wire;
  bool open_gripper = false;
  std::size_t loop_index = 0;
  RepairRequest repair;
  bool json = false, no_control = false, open_in_place = false;
  double cell_size = 0;
  double synthesis_time_limit = 10;  // seconds (scene mode)
  std::optional<std::uint64_t> replay, seed;
  SceneSynthesisRequest synthesis;  // scene mode
  EscapeOptions e;
};

// The object's tet mesh for rigid or deformable trials, of the suite's escape stage's cell size
// (escape_cell_size) unless `cell_size` > 0 is given, so that a trial here is the suite's trial.
TetMesh object_tets(const SurfaceMesh& mesh, double cell_size, bool deformable) {
  TetOptions tet_options;
  tet_options.cell_size = escape_cell_size(mesh, deformable, cell_size);
  if (cell_size > 0) tet_options.cell_size_name = "--cell-size";
  const TetMesh tets = tetrahedralize(mesh, tet_options);
  return TetMesh{tets.vertices, tets.tets, {}, {}};
}

// One trial replayed, printed.
int print_replay(const Options& o, const EscapeSetup& setup) {
  const Stopwatch watch;
  const TrialResult t = run_escape_trial(setup, o.e, *o.replay);
  const double wall_ms = watch.elapsed_ms();
  if (o.json) {
    std::cout << to_json(t, o.e.deformable, wall_ms).dump(2) << '\n';
  } else {
    std::printf(
        "replay of seed %llu: %s; largest distance from the loop %.4g m; "
        "simulated %.3g s in %.3g s wall\n",
        (unsigned long long)t.seed, t.escaped ? "escaped" : "no escape", t.max_distance, t.sim_time,
        wall_ms / 1000);
    if (o.e.deformable)
      std::printf("  largest strain %.3g, smallest wide part %.4g m, feature %s\n", t.max_strain,
                  t.min_wide_part, t.kept_feature ? "kept" : "not kept");
  }
  return kExitOk;
}

std::string feature_text(const CagingFeature& f) {
  char buffer[160];
  if (is_handle(f))
    std::snprintf(buffer, sizeof buffer, "handle (epsilon_h %.4g m)", feature_epsilon(f));
  else
    std::snprintf(buffer, sizeof buffer, "%s (d %.4g m, epsilon %.4g m)", feature_name(f).c_str(),
                  feature_d(f), feature_epsilon(f));
  return buffer;
}

std::string reasons_text(const std::vector<std::string>& reasons) {
  std::string text;
  for (const std::string& why : reasons) text += (text.empty() ? "" : "; ") + why;
  return text;
}

// `escape SCENE`: the scene's cage synthesised, then the trials on it and on it opened.
int run_scene(const Options& o, const ObjectInput& object) {
  const GripperModel model =
      load_gripper(o.gripper.empty() ? scene_gripper_path(*object.scene) : o.gripper);
  SceneSynthesisOptions synthesis_options = scene_synthesis_options(o.synthesis);
  synthesis_options.time_limit = o.synthesis_time_limit;
  const SceneSynthesis synthesis =
      synthesize_scene(*object.scene, object.mesh, model, synthesis_options);
  const EscapeConfiguration config = escape_configuration(synthesis);
  nlohmann::json j = {{"object", object.name}, {"synthesis", to_json(model, synthesis)}};
  j["certified"] = config.certified;
  j["configuration"] = configuration_name(config);
  if (config.certificate) {
    j["verdict"] = to_string(config.certificate->verdict);
    j["theorem"] = to_string(config.certificate->theorem);
    j["reasons"] = config.certificate->reasons;
    j["attempt"] = config.attempt;
  }
  if (!o.json) {
    std::printf("%s: %s method, %d hand(s), synthesis seed %llu\n", object.name.c_str(),
                to_string(synthesis.method).c_str(), synthesis.hands,
                (unsigned long long)synthesis.seed);
    if (config.feature) std::printf("  feature: %s\n", feature_text(*config.feature).c_str());
    if (config.certified)
      std::printf("  certified cage: verdict %s by %s\n",
                  to_string(config.certificate->verdict).c_str(),
                  to_string(config.certificate->theorem).c_str());
    else if (config.certificate)
      std::printf(
          "  NOT certified: no attempt certified; testing attempt %d, the last verified one "
          "(verdict %s by %s: %s)\n",
          config.attempt + 1, to_string(config.certificate->verdict).c_str(),
          to_string(config.certificate->theorem).c_str(),
          reasons_text(config.certificate->reasons).c_str());
  }
  if (config.poses.empty()) {
    if (o.json)
      std::cout << j.dump(2) << '\n';
    else
      std::printf("  nothing to test: %s\n", nothing_to_test_reason(synthesis).c_str());
    return kExitNoResult;
  }
  const TetMesh tets = object_tets(object.mesh, o.cell_size, o.e.deformable);
  EscapeSetup setup = synthesis_escape_setup(object.mesh, tets, model, synthesis);
  if (o.replay) return print_replay(o, setup);
  j["tets"] = tets.tets.size();
  const TimedEscapeReport caged = run_timed_escape_trials(setup, o.e);
  j["caged"] = to_json(caged);
  std::optional<TimedEscapeReport> control;
  if (!o.no_control) {
    setup.obstacles = gripper_obstacles(
        model, o.open_in_place ? opened(model, config.poses) : released(model, config.poses));
    control = run_timed_escape_trials(setup, o.e);
    j["opened"] = to_json(*control);
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("  %zu tetrahedra, trial seed %llu\n", tets.tets.size(),
                (unsigned long long)o.e.seed);
    print_report(config.certified ? "certified cage" : "uncertified configuration", caged);
    if (control)
      print_report(o.open_in_place || config.poses.size() == 1
                       ? "grippers opened (control)"
                       : "first gripper opened, the others let go (control)",
                   *control);
  }
  return kExitOk;
}

// `escape OBJECT --boxes/--grippers`: the tools as given.
int run_files(const Options& o, const ObjectInput& object) {
  EscapeSetup setup;
  setup.object = object.mesh;
  std::optional<GripperModel> model;
  std::vector<GripperPose> poses;
  std::optional<WireTools> wire;
  if (!o.grippers.empty()) {
    model = load_gripper(o.gripper.empty() ? default_gripper_path() : o.gripper);
    poses = poses_from_json(read_json_file(o.grippers), *model, o.grippers);
    setup.obstacles = gripper_obstacles(*model, poses);
  } else if (!o.wire.empty()) {
    setup.loop = loop_from_json(read_json_file(o.wire), o.wire, o.loop_index);
    wire = wire_tools(setup.loop, object.mesh);
    setup.obstacles = wire_boxes(*wire);
  } else {
    setup.obstacles = boxes_from_json(read_json_file(o.boxes), o.boxes);
  }
  if (!wire) {  // a wire is its own loop
    if (!o.loop.empty())
      setup.loop = loop_from_json(read_json_file(o.loop), o.loop, o.loop_index);
    else if (poses.size() == 1)
      setup.loop = caging_loop(*model, poses[0]);
    else
      throw InputError("escape: give the caging loop with --loop");
  }
  setup.features = kept_features_from_files(o.neck, o.fork);
  const std::vector<OrientedBox> open_boxes =
      o.open_boxes.empty() ? std::vector<OrientedBox>{}
                           : boxes_from_json(read_json_file(o.open_boxes), o.open_boxes);
  // Every file read and checked: now the work.
  setup.tets = object_tets(object.mesh, o.cell_size, o.e.deformable);
  if (o.e.deformable && setup.features.empty())
    std::cerr << "escape: no --neck or --fork given, the whole object is ordinary material\n";
  if (o.replay) return print_replay(o, setup);
  const TimedEscapeReport caged = run_timed_escape_trials(setup, o.e);
  nlohmann::json j = {
      {"object", object.name}, {"tets", setup.tets.tets.size()}, {"caged", to_json(caged)}};
  if (wire)
    j["wire"] = {{"radius", wire->radius},
                 {"largest_offset", wire->largest_offset},
                 {"boxes", setup.obstacles.size()}};
  std::optional<TimedEscapeReport> control;
  if (!o.no_control && (!o.open_boxes.empty() || o.open_gripper || wire)) {
    EscapeSetup open_setup = setup;
    if (wire)  // the opened loop: the last half of each tool curve left out
      open_setup.obstacles =
          wire_boxes(wire_tools(opened_loop(setup.loop), object.mesh, wire->radius));
    else
      open_setup.obstacles =
          o.open_gripper ? gripper_obstacles(*model, opened(*model, poses)) : open_boxes;
    control = run_timed_escape_trials(open_setup, o.e);
    j["opened"] = to_json(*control);
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s: %zu tetrahedra\n", object.name.c_str(), setup.tets.tets.size());
    if (wire)
      std::printf("wire of radius %.3g mm as %zu boxes; loop moved out by up to %.3g mm\n",
                  1e3 * wire->radius, setup.obstacles.size(), 1e3 * wire->largest_offset);
    print_report("tools as given", caged);
    if (control) print_report("tools opened (control)", *control);
  }
  return kExitOk;
}

const CommandRegistration registration{Command{
    "escape",
    "Escape trials in Bullet: the scene's synthesised cage (or given tools) fixed, the object "
    "pushed at random; rigid or deformable; opened-gripper control.",
    60, [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object,
                     "Scene (*.json: its cage is synthesised) or mesh file with --boxes/--grippers")
          ->required();
      auto* boxes = app.add_option("--boxes", o->boxes, "Caging tools: boxes JSON (docs/cli.md)");
      auto* grippers = app.add_option("--grippers", o->grippers,
                                      "Caging tools: gripper poses JSON (docs/cli.md)")
                           ->excludes(boxes);
      app.add_option("--wire", o->wire,
                     "Caging tool: a loop (JSON, e.g. a surface loop of `loops`) as a wire, "
                     "moved clear of the surface as the planner's; control: half of it left out")
          ->excludes(boxes)
          ->excludes(grippers);
      app.add_option("--gripper", o->gripper,
                     "Gripper description (JSON) or URDF annotation (default: the scene's "
                     "gripper, else the PR2)");
      app.add_flag("--open-gripper", o->open_gripper,
                   "Control: the same trials with every gripper opened to its widest (phi max)")
          ->needs(grippers);
      app.add_option("--loop", o->loop,
                     "The caging loop (JSON of a loop, or a report with loops); default with one "
                     "gripper: its caging loop");
      app.add_option("--loop-index", o->loop_index,
                     "Which loop of a report with several (default 0 = the first)")
          ->transform(integer_in(kIndexRange));
      app.add_option("--neck", o->neck, "Neck JSON: the feature a deformable object keeps");
      app.add_option("--fork", o->fork, "Double fork JSON: the feature a deformable object keeps");
      app.add_option("--open-boxes", o->open_boxes,
                     "Control: the tools opened (boxes JSON); the same trials are run with them");
      app.add_flag("--no-control", o->no_control,
                   "Skip the opened-gripper control (a scene runs it by default)");
      app.add_flag("--open-in-place", o->open_in_place,
                   "Scene control: open every gripper where it is (default: the first opened, "
                   "the others let go)");
      add_scene_synthesis_options(app, o->synthesis);
      app.add_option("--synth-time-limit", o->synthesis_time_limit,
                     "Scene synthesis: seconds the search may take (default 10, as synth's "
                     "--time-limit; a loaded machine may need more to reach the same cage)")
          ->check(number_in(kSynthesisTimeRange));
      app.add_option("--trials", o->e.trials, "Number of trials (default 16)")
          ->transform(integer_in(kCountRange));
      app.add_option("--seed", o->seed,
                     "Global trial seed (trial i uses a seed mixed from it and i); default: the "
                     "scene's seed, else 1")
          ->transform(integer_in(kSeedRange));
      app.add_option("--replay", o->replay,
                     "Run only the trial with this trial seed (as a report prints it)")
          ->transform(integer_in(kTrialSeedRange));
      app.add_flag("--deformable", o->e.deformable, "Soft body from the tetrahedral mesh");
      app.add_option("--sim-time", o->e.sim_time, "Simulated seconds per trial (default 2)")
          ->check(number_in(above_up_to(0, 3600)));
      app.add_option("--dt", o->e.dt, "Time step (s; default and at most 1/480)")
          ->check(number_in(above_up_to(0, kLargestTimeStep)));
      app.add_option("--iterations", o->e.solver_iterations,
                     "Rigid bodies' solver iterations (default 30)")
          ->transform(integer_in({1, 10000, std::nullopt}));
      app.add_option("--soft-iterations", o->e.soft_iterations,
                     "Soft body's position iterations per step (default 10; the stiffness "
                     "values are converted to close the same stretch per step)")
          ->transform(integer_in({1, 10000, std::nullopt}));
      app.add_option("--threshold", o->e.escape_threshold,
                     "Escape distance from the loop (m; 0 = default: twice the object's size)")
          ->check(number_in(kLengthOrZero));
      app.add_option("--density", o->e.density, "kg/m^3 (default 500)")
          ->check(number_in(above_up_to(0, 1e5)));
      app.add_option("--force", o->e.force, "Largest push (N; 0 = default: 3 m g)")
          ->check(number_in(closed_range(0, 1e6)));
      app.add_option("--torque", o->e.torque, "Largest torque (N m; 0 = default: from the inertia)")
          ->check(number_in(closed_range(0, 1e6)));
      app.add_option("--stiffness", o->e.stiffness, "Soft material link stiffness (default 0.05)")
          ->check(number_in(above_up_to(0, 1)));
      app.add_option("--feature-stiffness", o->e.feature_stiffness,
                     "Link stiffness inside the kept feature (default 1)")
          ->check(number_in(above_up_to(0, 1)));
      app.add_flag(
          "--soft-wide-parts", [o](std::int64_t) { o->e.keep_wide_parts = false; },
          "Control: do not keep the neck's wide parts (outside the deformation class)");
      app.add_option("--cell-size", o->cell_size,
                     "Tetrahedral mesh cell size (m; 0 = default, as in the suite: 2/70 of the "
                     "bounding-box diagonal rigid, 4/70 deformable)")
          ->check(number_in(kLengthOrZero));
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o, &app]() {
        const bool files = !o->boxes.empty() || !o->grippers.empty() || !o->wire.empty();
        if (!o->wire.empty())
          for (const char* name : {"--loop", "--open-boxes", "--gripper", "--open-gripper"})
            if (app.count(name) > 0)
              throw InputError(std::string("escape: ") + name +
                               " is not for --wire: the wire is its own loop and its control "
                               "leaves half of it out");
        if (!files) {
          for (const char* name : {"--neck", "--fork", "--loop", "--loop-index", "--open-boxes"})
            if (app.count(name) > 0)
              throw InputError(std::string("escape: ") + name +
                               " is for tools given with --boxes, --grippers or --wire; a scene's "
                               "cage, loop and kept feature come from its synthesis");
        } else if (scene_synthesis_options_given(app)) {
          throw InputError(
              "escape: --method, --hands, --synth-seed and --tries synthesise a scene's cage; "
              "not with --boxes, --grippers or --wire");
        } else if (app.count("--synth-time-limit") > 0) {
          throw InputError(
              "escape: --synth-time-limit limits a scene's synthesis; not with --boxes, "
              "--grippers or --wire");
        }
        const ObjectInput object = load_object_argument(o->object, o->repair);
        if (!files && !object.scene)
          throw InputError(
              "escape: give a scene, or the caging tools with --boxes, --grippers or --wire");
        o->e.seed = o->seed ? *o->seed : (files || !object.scene ? 1 : object.scene->seed);
        return files ? run_files(*o, object) : run_scene(*o, object);
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::escape_command
