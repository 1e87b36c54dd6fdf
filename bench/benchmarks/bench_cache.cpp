// The cache of tet meshes, distance fields and skeletons (base/content_store.hpp) on the bear
// scene's features, necks and double forks both (what `cagebench loops bear --features both`
// computes before its loops): cold (no store: everything computed) against warm (every entry in
// a store of a temporary folder, filled before timing). Medians of five runs each; the ratio is
// the cold median over the warm one.

#include "cagebench/base/content_store.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/features/analysis.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

namespace {

const cagebench::SurfaceMesh& bear() {
  static const cagebench::SurfaceMesh mesh =
      cagebench::scene_object_mesh(cagebench::load_scene(CAGEBENCH_SOURCE_DIR "/scenes/bear.json"));
  return mesh;
}

cagebench::FeatureOptions both() {
  cagebench::FeatureOptions options;
  options.forks_always = true;
  return options;
}

void BM_BearFeaturesCold(benchmark::State& state) {
  cagebench::set_default_content_store(nullptr);
  std::size_t found = 0;
  for (auto _ : state) {
    const cagebench::FeatureAnalysis a = cagebench::detect_features(bear(), both());
    found = a.necks->necks.size() + a.forks->forks.size();
  }
  state.counters["features"] = static_cast<double>(found);
}

void BM_BearFeaturesWarm(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("cagebench_bench_cache_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  cagebench::set_default_content_store(
      std::make_shared<const cagebench::ContentStore>(dir.string(), std::uint64_t{1} << 32));
  cagebench::detect_features(bear(), both());  // fills the store
  std::size_t found = 0;
  for (auto _ : state) {
    const cagebench::FeatureAnalysis a = cagebench::detect_features(bear(), both());
    found = a.necks->necks.size() + a.forks->forks.size();
  }
  state.counters["features"] = static_cast<double>(found);
  cagebench::set_default_content_store(nullptr);
  std::filesystem::remove_all(dir);
}

BENCHMARK(BM_BearFeaturesCold)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_BearFeaturesWarm)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
