// Building the procedural objects at their default resolution, and loading a scene's object.

#include "cagebench/bench/scene.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

namespace {

void BM_MakeProcedural(benchmark::State& state, const std::string& recipe) {
  std::size_t faces = 0;
  for (auto _ : state) {
    const cagebench::ProceduralObject object = cagebench::make_procedural(recipe);
    faces = object.mesh.faces.size();
    benchmark::DoNotOptimize(object.analytic_volume);
  }
  state.counters["faces"] = static_cast<double>(faces);
}

void BM_SceneObjectMesh(benchmark::State& state, const std::string& scene_name) {
  const cagebench::Scene scene =
      cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + scene_name + ".json");
  for (auto _ : state)
    benchmark::DoNotOptimize(cagebench::scene_object_mesh(scene).vertices.data());
}

const bool registered = [] {
  for (const auto& recipe : cagebench::procedural_recipes())
    benchmark::RegisterBenchmark(("make_procedural/" + recipe).c_str(), BM_MakeProcedural, recipe)
        ->Unit(benchmark::kMillisecond);
  for (const char* scene : {"dumbbell", "bear"})
    benchmark::RegisterBenchmark((std::string("scene_object_mesh/") + scene).c_str(),
                                 BM_SceneObjectMesh, std::string(scene))
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
