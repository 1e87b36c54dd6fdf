// Handle loops (genus, homology basis, kinds, interior loops) on a 20k-face scanned-looking mug
// and on the two-ring object; the target is at most 100 ms median for the mug.

#include "cagebench/features/handles.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/mesh/scan_noise.hpp"

#include <benchmark/benchmark.h>

namespace {

// The mug at 70 segments a turn (about 20k faces), every vertex moved up to 0.3% of its
// bounding-box diagonal.
cagebench::SurfaceMesh noisy_mug() {
  const cagebench::SurfaceMesh mug = cagebench::make_procedural("mug", {}, 70).mesh;
  cagebench::Box box{mug.vertices.front(), mug.vertices.front()};
  for (const auto& p : mug.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return cagebench::with_scan_noise(mug, 0.003 * box.diagonal(), 1);
}

void BM_FindHandles(benchmark::State& state, const cagebench::SurfaceMesh& mesh) {
  std::size_t loops = 0;
  for (auto _ : state) {
    const cagebench::HandleAnalysis analysis = cagebench::find_handles(mesh);
    loops = analysis.loops.size();
    benchmark::DoNotOptimize(analysis.genus);
  }
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
  state.counters["loops"] = static_cast<double>(loops);
}

const bool registered = [] {
  static const cagebench::SurfaceMesh mug = noisy_mug();
  static const cagebench::SurfaceMesh rings = cagebench::make_procedural("two_rings").mesh;
  benchmark::RegisterBenchmark("find_handles/noisy_mug_20k", BM_FindHandles, mug)
      ->Unit(benchmark::kMillisecond)
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
  benchmark::RegisterBenchmark("find_handles/two_rings", BM_FindHandles, rings)
      ->Unit(benchmark::kMillisecond)
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
