// Neck detection speed: the libcgal-demo bear at the paper's size (about 13k tet vertices; the
// paper reports 2472 ms for its neck detection) and the bear meshed to about 1M tet vertices;
// single distance queries, point and segment.
// Tetrahedralisation is timed apart from neck detection (distance field, filtration, paths).
// Stage benchmarks report wall time and the CPU time of all threads (on a shared machine the
// wall time also counts waiting for a core).
// Distances are to the tet mesh's boundary, as find_necks computes them.

#include "cagebench/features/distance_field.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace cagebench {
namespace {

// The bear, 0.4 m tall (its up axis is y).
const SurfaceMesh& bear() {
  static const SurfaceMesh mesh = [] {
    SurfaceMesh m = read_mesh(packaged_mesh("bear.off"));
    const Box box = bounding_box(m);
    const double scale = 0.4 / box.size().y();
    for (Vec3& p : m.vertices) p = (p - box.min) * scale;
    return m;
  }();
  return mesh;
}

struct Meshed {
  TetMesh mesh;
  double cell_size = 0;
  double tet_ms = 0;
};

Meshed mesh_bear(double cell_size) {
  Meshed m;
  m.cell_size = cell_size;
  const auto start = std::chrono::steady_clock::now();
  m.mesh = tetrahedralize(bear(), {.cell_size = cell_size});
  m.tet_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return m;
}

const Meshed& paper_size_bear() {
  static const Meshed m = mesh_bear(default_cell_size(bear()));
  return m;
}

// About 1M tet vertices (1.0M measured): the default cell size divided by 4.55. Meshing takes
// about two minutes; it is done once and reported as the tetrahedralisation_ms counter.
const Meshed& large_bear() {
  static const Meshed m = mesh_bear(default_cell_size(bear()) / 4.55);
  return m;
}

void counters(benchmark::State& state, const Meshed& m) {
  state.counters["tet_vertices"] = static_cast<double>(m.mesh.vertices.size());
  state.counters["tets"] = static_cast<double>(m.mesh.tets.size());
  state.counters["tetrahedralisation_ms"] = m.tet_ms;
}

void BM_BearTetrahedralisation(benchmark::State& state) {
  for (auto _ : state) {
    const TetMesh mesh = tetrahedralize(bear(), {});
    benchmark::DoNotOptimize(mesh.tets.data());
    state.counters["tet_vertices"] = static_cast<double>(mesh.vertices.size());
  }
}
BENCHMARK(BM_BearTetrahedralisation)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

void BM_BearDistanceField(benchmark::State& state) {
  const Meshed& m = paper_size_bear();
  for (auto _ : state) {
    const SurfaceQueries surface(boundary_surface(m.mesh));
    benchmark::DoNotOptimize(distance_field(m.mesh, surface).data());
  }
  counters(state, m);
}
BENCHMARK(BM_BearDistanceField)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// One thread, one query per interior vertex (CPU time per query: the cost of an exact distance).
void BM_BearDistanceQuery(benchmark::State& state) {
  const Meshed& m = paper_size_bear();
  const SurfaceQueries surface(boundary_surface(m.mesh));
  std::vector<Vec3> interior;
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i)
    if (!m.mesh.on_boundary[i]) interior.push_back(m.mesh.vertices[i]);
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(surface.distance(interior[next]));
    if (++next == interior.size()) next = 0;
  }
}
BENCHMARK(BM_BearDistanceQuery)->Unit(benchmark::kMicrosecond);

// The least distance along a short segment (a tet edge between interior vertices, as a neck's
// path is made of): the exact segment-surface distance of the triangle hierarchy.
void BM_BearSegmentMinimumDistance(benchmark::State& state) {
  const Meshed& m = paper_size_bear();
  const SurfaceQueries surface(boundary_surface(m.mesh));
  std::vector<std::pair<Vec3, Vec3>> edges;
  for (const auto& t : m.mesh.tets)
    if (!m.mesh.on_boundary[t[0]] && !m.mesh.on_boundary[t[1]])
      edges.emplace_back(m.mesh.vertices[t[0]], m.mesh.vertices[t[1]]);
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(surface.min_distance_along(edges[next].first, edges[next].second));
    if (++next == edges.size()) next = 0;
  }
}
BENCHMARK(BM_BearSegmentMinimumDistance)->Unit(benchmark::kMicrosecond);

// Each boundary triangle split into 16 (edges 4 times shorter, the same surface): queries from
// the same vertices see triangles as small, relative to their distance, as in the mesh with 1M
// tet vertices, without its two minutes of meshing.
SurfaceMesh subdivided(const SurfaceMesh& s, int times) {
  SurfaceMesh out = s;
  for (int t = 0; t < times; ++t) {
    SurfaceMesh next{out.vertices, {}};
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = middle.emplace(key, static_cast<int>(next.vertices.size()));
      if (inserted) next.vertices.push_back(0.5 * (out.vertices[a] + out.vertices[b]));
      return it->second;
    };
    for (const auto& f : out.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.faces.push_back({f[0], ab, ca});
      next.faces.push_back({ab, f[1], bc});
      next.faces.push_back({ca, bc, f[2]});
      next.faces.push_back({ab, bc, ca});
    }
    out = std::move(next);
  }
  return out;
}

void BM_BearFineSurfaceDistanceQuery(benchmark::State& state) {
  const Meshed& m = paper_size_bear();
  const SurfaceMesh fine = subdivided(boundary_surface(m.mesh), 2);
  const SurfaceQueries surface(fine);
  std::vector<Vec3> interior;
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i)
    if (!m.mesh.on_boundary[i]) interior.push_back(m.mesh.vertices[i]);
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(surface.distance(interior[next]));
    if (++next == interior.size()) next = 0;
  }
  state.counters["triangles"] = static_cast<double>(fine.faces.size());
}
BENCHMARK(BM_BearFineSurfaceDistanceQuery)->Unit(benchmark::kMicrosecond);

// The filtration and paths of find_necks on a distance field computed beforehand.
void filtration_and_paths(benchmark::State& state, const Meshed& m) {
  const SurfaceQueries surface(boundary_surface(m.mesh));
  const std::vector<double> distance = distance_field(m.mesh, surface);
  std::size_t necks = 0;
  for (auto _ : state) necks = find_necks(m.mesh, distance, {}, &surface).necks.size();
  counters(state, m);
  state.counters["necks"] = static_cast<double>(necks);
}

void BM_BearFiltrationAndPaths(benchmark::State& state) {
  filtration_and_paths(state, paper_size_bear());
}
BENCHMARK(BM_BearFiltrationAndPaths)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Neck detection as find_necks does it after tetrahedralisation: the surface queries, the
// distance field, the filtration and the paths.
void neck_detection(benchmark::State& state, const Meshed& m) {
  std::size_t necks = 0;
  for (auto _ : state) {
    const SurfaceQueries surface(boundary_surface(m.mesh));
    const std::vector<double> distance = distance_field(m.mesh, surface);
    necks = find_necks(m.mesh, distance, {}, &surface).necks.size();
  }
  counters(state, m);
  state.counters["necks"] = static_cast<double>(necks);
}

// Target: 25 ms median.
void BM_BearNeckDetection(benchmark::State& state) {
  neck_detection(state, paper_size_bear());
}
BENCHMARK(BM_BearNeckDetection)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_LargeBearDistanceField(benchmark::State& state) {
  const Meshed& m = large_bear();
  for (auto _ : state) {
    const SurfaceQueries surface(boundary_surface(m.mesh));
    benchmark::DoNotOptimize(distance_field(m.mesh, surface).data());
  }
  counters(state, m);
}
BENCHMARK(BM_LargeBearDistanceField)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_LargeBearFiltrationAndPaths(benchmark::State& state) {
  filtration_and_paths(state, large_bear());
}
BENCHMARK(BM_LargeBearFiltrationAndPaths)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Neck detection after tetrahedralisation on about 1M tet vertices (target: 5 s).
void BM_LargeBearNeckDetection(benchmark::State& state) {
  neck_detection(state, large_bear());
}
BENCHMARK(BM_LargeBearNeckDetection)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace cagebench

BENCHMARK_MAIN();
