// Caging loops on the surface (Algorithm 3): one certified loop around the libcgal-demo bear's
// neck (the bear scene: 0.4 m tall, 13,826 surface vertices), certificate included, with the
// surface graph and queries prebuilt; and their preparation timed apart. Medians are reported.

#include "cagebench/bench/scene.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/necks.hpp"

#include <benchmark/benchmark.h>

namespace {

struct BearNeck {
  cagebench::SurfaceMesh mesh;
  cagebench::Neck neck;
};

const BearNeck& bear() {
  static const BearNeck b = [] {
    BearNeck out;
    out.mesh = cagebench::scene_object_mesh(
        cagebench::load_scene(CAGEBENCH_SOURCE_DIR "/scenes/bear.json"));
    out.neck = cagebench::find_necks(out.mesh).necks.at(0);
    return out;
  }();
  return b;
}

void BM_BearNeckLoop(benchmark::State& state) {
  const BearNeck& b = bear();
  const cagebench::SurfaceGraph graph(b.mesh);
  const cagebench::SurfaceQueries surface(b.mesh);
  cagebench::CagingLoopOptions options;
  options.shorten = state.range(0) != 0;
  bool found = false;
  for (auto _ : state) {
    const cagebench::FeatureLoop loop =
        cagebench::neck_caging_loop(graph, surface, b.neck, options);
    found = loop.found;
    benchmark::DoNotOptimize(loop.length);
  }
  state.counters["found"] = found;
  state.counters["surface_vertices"] = static_cast<double>(b.mesh.vertices.size());
}
BENCHMARK(BM_BearNeckLoop)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

void BM_BearSurfacePreparation(benchmark::State& state) {
  const BearNeck& b = bear();
  for (auto _ : state) {
    const cagebench::SurfaceGraph graph(b.mesh);
    const cagebench::SurfaceQueries surface(b.mesh);
    benchmark::DoNotOptimize(&graph);
  }
}
BENCHMARK(BM_BearSurfacePreparation)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
