// Double fork search (Definition 12 on a curve skeleton), timed apart from skeletonisation.
//
// The skeleton of about 1.5k vertices is the MCF skeleton of a dense procedural table
// (resolution 120, minimum skeleton edge 0.22 mm); the paper's search took 1776 ms on a
// 1148-vertex table skeleton and 3799 ms on a 1584-vertex screen skeleton. A second case is a
// synthetic tree of the same size with many more leaves, the search's hard case.
//
// The skeleton is computed once (1.5-2 minutes wall time on the shared 2-core build machine) and
// its time is reported as the counter skeleton_ms of BM_LargestForkDenseTable; the searches alone
// are timed.
//
// Run: build/bench/bench_forks --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/skeleton.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

namespace {

using namespace cagebench;

constexpr int kTableResolution = 120;
constexpr double kMinEdgeLength = 0.00022;

const SurfaceMesh& dense_table() {
  static const SurfaceMesh mesh = make_procedural("table", {}, kTableResolution).mesh;
  return mesh;
}

struct TimedSkeleton {
  Skeleton skeleton;
  double ms = 0;
};

const TimedSkeleton& table_skeleton() {
  static const TimedSkeleton timed = [] {
    SkeletonOptions options;
    options.min_edge_length = kMinEdgeLength;
    const auto t0 = std::chrono::steady_clock::now();
    TimedSkeleton t{skeletonize(dense_table(), options), 0};
    t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return t;
  }();
  return timed;
}

// A random tree of `vertices` vertices with `leaves` branches of random lengths, drawn as
// random walks from random attachment points (seeded, so always the same tree).
Skeleton synthetic_tree(int vertices, int leaves) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  Skeleton s;
  s.vertices.push_back(Vec3::Zero());
  const int per_branch = (vertices - 1) / leaves;
  for (int b = 0; b < leaves; ++b) {
    int at = std::uniform_int_distribution<int>(0, static_cast<int>(s.vertices.size()) - 1)(rng);
    const Vec3 direction = Vec3(step(rng), step(rng), step(rng)).normalized();
    const int length =
        b == leaves - 1 ? vertices - static_cast<int>(s.vertices.size()) : per_branch;
    for (int k = 0; k < length; ++k) {
      const Vec3 next =
          s.vertices[at] + 0.01 * direction + 0.002 * Vec3(step(rng), step(rng), step(rng));
      s.vertices.push_back(next);
      const int id = static_cast<int>(s.vertices.size()) - 1;
      s.edges.push_back({at, id});
      at = id;
    }
  }
  s.size.assign(s.vertices.size(), 0.01);
  return s;
}

void report(benchmark::State& state, const Skeleton& s, const ForkSearchStats& stats) {
  state.counters["skeleton_vertices"] = static_cast<double>(s.vertices.size());
  state.counters["leaves"] = static_cast<double>(stats.leaves);
  state.counters["evaluated"] = static_cast<double>(stats.evaluated);
}

void BM_LargestForkDenseTable(benchmark::State& state) {
  const Skeleton& s = table_skeleton().skeleton;
  ForkSearchStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(find_double_forks(s, {}, &stats));
  report(state, s, stats);
  // Skeletonisation, run once before the search is timed.
  state.counters["skeleton_ms"] = table_skeleton().ms;
  state.counters["mesh_vertices"] = static_cast<double>(dense_table().vertices.size());
}
BENCHMARK(BM_LargestForkDenseTable)->Unit(benchmark::kMillisecond);

void BM_ForksAboveHalfDenseTable(benchmark::State& state) {
  const Skeleton& s = table_skeleton().skeleton;
  const double best = find_double_forks(s).at(0).d;
  ForkSearchStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(find_double_forks(s, {.min_d = 0.5 * best, .max_forks = 10}, &stats));
  report(state, s, stats);
  state.counters["qualifying"] = static_cast<double>(stats.qualifying);
}
BENCHMARK(BM_ForksAboveHalfDenseTable)->Unit(benchmark::kMillisecond);

void BM_LargestForkSyntheticTree(benchmark::State& state) {
  const Skeleton s = synthetic_tree(1500, static_cast<int>(state.range(0)));
  ForkSearchStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(find_double_forks(s, {}, &stats));
  report(state, s, stats);
}
BENCHMARK(BM_LargestForkSyntheticTree)->Arg(16)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
