// One deformable escape trial on the certified cage of each scene of the default suite's escape
// stage, as the suite runs it: the soft body meshed at escape_cell_size, the synthesised neck or
// fork kept as a rigid core, 1 s simulated, the suite's first trial seed. One trial per
// iteration on the calling thread, so that the CPU time is the trial's own; run with
// --benchmark_repetitions=5 for medians. Counters: soft nodes and links, the trial's largest
// strain, whether it escaped (0 expected).

#include "cagebench/bench/escape_json.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/robots/gripper.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

namespace {

struct SoftCage {
  cagebench::SurfaceMesh mesh;
  cagebench::GripperModel model;
  cagebench::SceneSynthesis synthesis;
  cagebench::TetMesh tets;
};

// The scene's synthesis and soft-body tet mesh, computed once per scene.
const SoftCage& soft_cage(const std::string& name) {
  static std::map<std::string, std::unique_ptr<SoftCage>> cache;
  auto& entry = cache[name];
  if (!entry) {
    const cagebench::Scene scene =
        cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + name + ".json");
    entry = std::make_unique<SoftCage>();
    entry->mesh = cagebench::scene_object_mesh(scene);
    entry->model = cagebench::load_gripper(cagebench::default_gripper_path());
    entry->synthesis = cagebench::synthesize_scene(scene, entry->mesh, entry->model,
                                                   cagebench::SceneSynthesisOptions{});
    cagebench::TetOptions options;
    options.cell_size = cagebench::escape_cell_size(entry->mesh, true);
    const cagebench::TetMesh tets = cagebench::tetrahedralize(entry->mesh, options);
    entry->tets = cagebench::TetMesh{tets.vertices, tets.tets, {}, {}};
  }
  return *entry;
}

void soft_trial(benchmark::State& state, const std::string& name) {
  const SoftCage& s = soft_cage(name);
  const cagebench::EscapeConfiguration config = cagebench::escape_configuration(s.synthesis);
  if (!config.certified) {
    state.SkipWithError("no certified cage");
    return;
  }
  const cagebench::EscapeSetup setup =
      cagebench::synthesis_escape_setup(s.mesh, s.tets, s.model, s.synthesis);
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
}
