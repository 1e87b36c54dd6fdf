// Surface reconstruction speed: 20k- and 50k-point clouds sampled uniformly by area from the
// procedural dumbbell, with Gaussian noise of 0.5% of its bounding-box diagonal and no normals
// (normals are estimated), as the reconstruction tests use. Target: 50k points in at most 5 s
// (median wall time).

#include "cagebench/geometry/surface_sampling.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/point_cloud.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

namespace cagebench {
namespace {

const PointCloud& dumbbell_cloud(std::size_t count) {
  static std::map<std::size_t, PointCloud> clouds;
  auto it = clouds.find(count);
  if (it == clouds.end()) {
    const ProceduralObject dumbbell = make_procedural("dumbbell");
    const double sigma = 0.005 * bounding_box(dumbbell.mesh).diagonal();
    PointCloud cloud;
    cloud.points = sample_surface(dumbbell.mesh, count, 7, sigma);
    it = clouds.emplace(count, std::move(cloud)).first;
  }
  return it->second;
}

void BM_ReconstructDumbbell(benchmark::State& state) {
  const PointCloud& cloud = dumbbell_cloud(static_cast<std::size_t>(state.range(0)));
  SurfaceReconstruction result;
  for (auto _ : state) {
    result = reconstruct_surface(cloud, "dumbbell cloud");
    benchmark::DoNotOptimize(result.mesh.faces.data());
  }
  state.counters["points"] = static_cast<double>(cloud.points.size());
  state.counters["faces"] = static_cast<double>(result.mesh.faces.size());
  state.counters["spacing_mm"] = 1000 * result.spacing;
  state.counters["mean_distance_mm"] = 1000 * result.mean_distance;
  state.counters["max_distance_mm"] = 1000 * result.max_distance;
}
BENCHMARK(BM_ReconstructDumbbell)
    ->Arg(20000)
    ->Arg(50000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace cagebench

BENCHMARK_MAIN();
