// Surface reconstruction speed: 20k- and 50k-point clouds sampled uniformly by area from the
// procedural dumbbell, with Gaussian noise of 0.5% of its bounding-box diagonal and no normals
// (normals are estimated), as the reconstruction tests use. Target: 50k points in at most 5 s
// (median wall time).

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

// `count` points uniform by area on the surface, each moved by isotropic Gaussian noise of
// standard deviation `sigma`; the same points on every platform for a given seed.
PointCloud sample_surface(const SurfaceMesh& mesh, std::size_t count, double sigma,
                          std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  auto normal = [&] {  // Box-Muller
    const double u = 1 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  };
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  PointCloud cloud;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t f = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), uniform() * total) -
            cumulative.begin(),
        mesh.faces.size() - 1);
    const auto& face = mesh.faces[f];
    const double s = std::sqrt(uniform()), t = uniform();
    const Vec3 p = (1 - s) * mesh.vertices[face[0]] + s * (1 - t) * mesh.vertices[face[1]] +
                   s * t * mesh.vertices[face[2]];
    const double x = normal(), y = normal(), z = normal();
    cloud.points.push_back(p + sigma * Vec3(x, y, z));
  }
  return cloud;
}

const PointCloud& dumbbell_cloud(std::size_t count) {
  static std::map<std::size_t, PointCloud> clouds;
  auto it = clouds.find(count);
  if (it == clouds.end()) {
    const ProceduralObject dumbbell = make_procedural("dumbbell");
    const double sigma = 0.005 * bounding_box(dumbbell.mesh).diagonal();
    it = clouds.emplace(count, sample_surface(dumbbell.mesh, count, sigma, 7)).first;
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
