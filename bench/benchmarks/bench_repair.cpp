// Repairing 20 000-face self-intersecting meshes: two interpenetrating tori (joined by the exact
// union) and a torus with one folded fan of triangles (alpha wrapped).

#include "cagebench/mesh/intake.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

#include <set>

namespace {

using cagebench::SurfaceMesh;
using cagebench::Vec3;

// The procedural torus at `resolution` segments around a turn.
SurfaceMesh torus(int resolution) {
  return cagebench::make_procedural("torus", {}, resolution).mesh;
}

SurfaceMesh two_tori(int resolution) {
  SurfaceMesh a = torus(resolution);
  const SurfaceMesh b = torus(resolution);
  const int offset = static_cast<int>(a.vertices.size());
  for (const Vec3& p : b.vertices) a.vertices.push_back(Vec3(p.x() + 0.05, p.z() + 0.02, p.y()));
  for (const auto& f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return a;
}

// Moves vertex 0 onto a vertex two edges away: its fan folds over its neighbours' faces.
SurfaceMesh folded_torus(int resolution) {
  SurfaceMesh m = torus(resolution);
  std::set<int> ring, second;
  for (const auto& f : m.faces)
    if (f[0] == 0 || f[1] == 0 || f[2] == 0) ring.insert(f.begin(), f.end());
  for (const auto& f : m.faces)
    for (int v : f)
      if (ring.count(v))
        for (int w : f)
          if (!ring.count(w)) second.insert(w);
  const int far = *second.begin();
  m.vertices[0] = m.vertices[far] + 1e-3 * (m.vertices[far] - m.vertices[0]);
  return m;
}

void BM_Repair(benchmark::State& state, SurfaceMesh (*make)(int)) {
  const SurfaceMesh mesh = make(static_cast<int>(state.range(0)));
  std::size_t steps = 0;
  double relative = 0;
  for (auto _ : state) {
    const cagebench::IntakeResult result =
        cagebench::intake_mesh(mesh, cagebench::IntakeOptions{}, "benchmark mesh");
    steps = result.report.steps.size();
    relative = result.report.deviation.relative;
  }
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["hausdorff_percent"] = 100 * relative;
}

}  // namespace

BENCHMARK_CAPTURE(BM_Repair, two_tori, two_tori)->Arg(80)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Repair, folded_torus, folded_torus)->Arg(112)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
