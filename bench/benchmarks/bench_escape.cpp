// Escape trials on the synthesised cages of the synthesis scenes (dumbbell, queen,
// monitor_two_hands), as `cagebench escape SCENE` runs them: rigid (tets at the default cell
// size) and soft (escape_cell_size, the neck or fork kept), the certified cage and the
// opened-gripper control. Counters: the median simulated-to-wall time ratio per trial, escapes,
// trials, (soft) trials that reached 10% strain. Trials per run: CAGEBENCH_ESCAPE_TRIALS
// (default 1000, the acceptance count). On two cores shared with other work (load 5) 16 trials
// per run took 521 s for the twelve runs, and 1000 rigid trials per run 2365 s for the six rigid
// runs, so the soft runs at 1000 take many hours; pass a smaller count for a quick look, and
// --benchmark_filter=rigid for the rigid runs only. BM_SoftTrial/SCENE: one deformable trial on
// the certified cage of each scene of the default suite's escape stage (run with
// --benchmark_filter=BM_SoftTrial --benchmark_repetitions=5 for medians).

#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/robots/gripper.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

namespace {

int trials_per_run() {
  const char* env = std::getenv("CAGEBENCH_ESCAPE_TRIALS");
  return env ? std::max(1, std::atoi(env)) : 1000;
}

struct SceneCage {
  cagebench::SurfaceMesh mesh;
  cagebench::GripperModel model;
  cagebench::SceneSynthesis synthesis;
  std::map<bool, cagebench::TetMesh> tets;  // by deformable
};

// The scene's synthesis and tet meshes, computed once per scene.
const SceneCage& scene_cage(const std::string& name) {
  static std::map<std::string, std::unique_ptr<SceneCage>> cache;
  auto& entry = cache[name];
  if (!entry) {
    const cagebench::Scene scene =
        cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + name + ".json");
    entry = std::make_unique<SceneCage>();
    entry->mesh = cagebench::scene_object_mesh(scene);
    entry->model = cagebench::load_gripper(cagebench::default_gripper_path());
    entry->synthesis = cagebench::synthesize_scene(scene, entry->mesh, entry->model,
                                                   cagebench::SceneSynthesisOptions{});
    for (bool deformable : {false, true}) {
      cagebench::TetOptions options;
      options.cell_size = deformable ? cagebench::escape_cell_size(entry->mesh, true)
                                     : cagebench::default_cell_size(entry->mesh);
      const cagebench::TetMesh tets = cagebench::tetrahedralize(entry->mesh, options);
      entry->tets[deformable] = cagebench::TetMesh{tets.vertices, tets.tets, {}, {}};
    }
  }
  return *entry;
}

void run(benchmark::State& state, const std::string& name, bool deformable, bool opened) {
  const SceneCage& s = scene_cage(name);
  const cagebench::EscapeConfiguration config = cagebench::escape_configuration(s.synthesis);
  if (config.poses.empty()) {
    state.SkipWithError("no configuration to test");
    return;
  }
  const cagebench::EscapeSetup setup = cagebench::synthesis_escape_setup(
      s.mesh, s.tets.at(deformable), s.model, s.synthesis, opened);
  cagebench::EscapeOptions options;
  options.trials = trials_per_run();
  options.seed = s.synthesis.seed;
  options.deformable = deformable;
  std::vector<double> ratios;
  int escapes = 0, trials = 0, deformed = 0, overlap = 0;
  for (auto _ : state) {
    const cagebench::TimedEscapeReport run = cagebench::run_timed_escape_trials(setup, options);
    const cagebench::EscapeReport& report = run.report;
    for (std::size_t i = 0; i < report.results.size(); ++i)
      if (run.trial_ms[i] > 0)
        ratios.push_back(1000 * report.results[i].sim_time / run.trial_ms[i]);
    escapes += report.escapes;
    deformed += report.deformed_trials;
    trials += report.trials;
    overlap = report.initial_overlap;
    options.seed += 1;
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  state.counters["sim_to_wall_median"] = ratios.empty() ? 0 : ratios[ratios.size() / 2];
  state.counters["trials"] = trials;
  state.counters["escapes"] = escapes;
  state.counters["certified"] = config.certified;
  state.counters["initial_overlap"] = overlap;
  if (deformable) state.counters["deformed"] = deformed;
}

// One deformable trial on the certified cage, as the suite runs it: 1 s simulated, the suite's
// first trial seed, on the calling thread so that the CPU time is the trial's own. Counters:
// soft nodes and links, the trial's largest strain, whether it escaped (0 expected).
void soft_trial(benchmark::State& state, const std::string& name) {
  const SceneCage& s = scene_cage(name);
  const cagebench::EscapeConfiguration config = cagebench::escape_configuration(s.synthesis);
  if (!config.certified) {
    state.SkipWithError("no certified cage");
    return;
  }
  const cagebench::EscapeSetup setup =
      cagebench::synthesis_escape_setup(s.mesh, s.tets.at(true), s.model, s.synthesis);
  cagebench::EscapeOptions options;
  options.deformable = true;
  options.sim_time = 1.0;  // the default suite's escape.sim_time
  const std::uint64_t seed = cagebench::trial_seed(s.synthesis.seed, 0);
  cagebench::TrialResult trial;
  for (auto _ : state) trial = cagebench::run_escape_trial(setup, options, seed);
  const cagebench::EscapeReport sizes = [&] {
    cagebench::EscapeOptions one = options;
    one.trials = 1;
    one.sim_time = options.dt;  // one step: only the soft body's size is read
    return cagebench::run_escape_trials(setup, one);
  }();
  state.counters["soft_nodes"] = sizes.soft_nodes;
  state.counters["soft_links"] = sizes.soft_links;
  state.counters["max_strain"] = trial.max_strain;
  state.counters["escaped"] = trial.escaped;
}

void register_all() {
  for (const std::string name : {"dumbbell", "queen", "monitor_two_hands"})
    for (bool deformable : {false, true})
      for (bool opened : {false, true})
        benchmark::RegisterBenchmark(
            ("BM_Escape/" + name + (deformable ? "/soft" : "/rigid") +
             (opened ? "/opened" : "/caged"))
                .c_str(),
            [=](benchmark::State& state) { run(state, name, deformable, opened); })
            ->Unit(benchmark::kSecond)
            ->Iterations(1)
            ->UseRealTime();
  for (const std::string name :
       {"dumbbell", "queen", "bear_synth", "monitor_two_hands", "mug_handle"})
    benchmark::RegisterBenchmark(("BM_SoftTrial/" + name).c_str(),
                                 [=](benchmark::State& state) { soft_trial(state, name); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
