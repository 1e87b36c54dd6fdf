// The disc radius R(u) (geometry/disc_radius.hpp): largest_disc for 1,000 points inside a spool
// of about 20,000 faces (a third in each flange's mid-plane, a third in the barrel), one thread
// and all threads, the surface queries prebuilt. Medians are reported.

#include "cagebench/geometry/disc_radius.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

namespace {

using cagebench::Vec3;

struct Scene {
  cagebench::ProceduralObject object;
  std::unique_ptr<cagebench::SurfaceQueries> surface;
  std::vector<Vec3> points;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.object = cagebench::make_procedural("spool", {}, 114);
    out.surface = std::make_unique<cagebench::SurfaceQueries>(out.object.mesh);
    out.surface->bvh();
    const auto& size = out.object.sizes;
    const double t = size.at("flange_thickness"), rf = size.at("flange_radius");
    const double rb = size.at("barrel_radius"), height = size.at("height");
    for (int i = 0; i < 1000; ++i) {
      const double a = 2.399963 * i;                  // golden angle
      const double f = std::fmod(0.618034 * i, 1.0);  // spread over [0, 1)
      const int part = i % 3;
      const double r = part == 2 ? 0.9 * rb * std::sqrt(f) : 0.9 * rf * std::sqrt(f);
      const double z = part == 0 ? t / 2 : part == 1 ? height - t / 2 : t + f * (height - 2 * t);
      out.points.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    return out;
  }();
  return s;
}

void BM_LargestDisc1000Points(benchmark::State& state) {
  const Scene& s = scene();
  double sum = 0;
  for (auto _ : state) {
    for (const Vec3& p : s.points) sum += cagebench::largest_disc(*s.surface, p).radius;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["faces"] = static_cast<double>(s.object.mesh.faces.size());
}
BENCHMARK(BM_LargestDisc1000Points)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LargestDiscs1000PointsParallel(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(cagebench::largest_discs(*s.surface, s.points));
  state.counters["faces"] = static_cast<double>(s.object.mesh.faces.size());
}
BENCHMARK(BM_LargestDiscs1000PointsParallel)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DiscRadiusOneNormal(benchmark::State& state) {
  const Scene& s = scene();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        cagebench::disc_radius(*s.surface, s.points[i % s.points.size()], Vec3::UnitZ()));
    ++i;
  }
}
BENCHMARK(BM_DiscRadiusOneNormal)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
