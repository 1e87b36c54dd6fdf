// Caging loops on the surface (Algorithm 3): one certified loop around the libcgal-demo bear's
// neck (the bear scene: 0.4 m tall, 13,826 surface vertices), certificate included, with the
// surface graph and queries prebuilt; the loop search around the bear's widest double fork (every
// candidate certified and refused, about 26: the paths' epsilons are proven once for all of
// them); and the preparation timed apart. Medians are reported.

#include "cagebench/bench/scene.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/double_fork.hpp"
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

// The bear's widest double fork (computed once: the skeleton takes seconds).
const cagebench::DoubleFork& bear_fork() {
  static const cagebench::DoubleFork fork =
      cagebench::analyze_double_forks(bear().mesh).forks.at(0);
  return fork;
}

void BM_BearForkLoop(benchmark::State& state) {
  const BearNeck& b = bear();
  const cagebench::DoubleFork& fork = bear_fork();
  const cagebench::SurfaceGraph graph(b.mesh);
  const cagebench::SurfaceQueries surface(b.mesh);
  std::size_t candidates = 0;
  for (auto _ : state) {
    const cagebench::FeatureLoop loop = cagebench::fork_caging_loop(graph, surface, fork);
    candidates = loop.candidates;
    benchmark::DoNotOptimize(loop.length);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
}
BENCHMARK(BM_BearForkLoop)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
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
