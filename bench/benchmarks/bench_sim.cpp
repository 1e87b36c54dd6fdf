// Gripper world and synthesis timings on procedural objects: one collision query and one
// approach-and-close on the dumbbell (bar radius 0.015 m), region-based synthesis per seed
// (1..20) on the dumbbell and the queen, loop-based synthesis on the dumbbell. The verifier here
// is geometric (the loop winds around the neck's axis, its gap narrower than the neck);
// certificate-checked timings belong to the synth command's benchmark.

#include "cagebench/mesh/procedural.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

const cagebench::GripperModel& pr2() {
  static const cagebench::GripperModel model =
      cagebench::load_gripper(cagebench::default_gripper_path());
  return model;
}

const cagebench::SurfaceMesh& dumbbell() {
  static const cagebench::SurfaceMesh mesh = cagebench::make_procedural("dumbbell").mesh;
  return mesh;
}

constexpr double kBarRadius = 0.015;

// The loop winds once around the z axis and its gaps are narrower than the neck's diameter.
bool winds_around_axis(const cagebench::Loop& loop, double neck_radius) {
  cagebench::Polyline closed;
  for (std::size_t t = 0; t < loop.tools.size(); ++t) {
    closed.insert(closed.end(), loop.tools[t].begin(), loop.tools[t].end());
    const cagebench::Vec3& next = loop.tools[(t + 1) % loop.tools.size()].front();
    if ((next - loop.tools[t].back()).norm() >= 2 * neck_radius) return false;
  }
  double winding = 0;
  for (std::size_t k = 0; k < closed.size(); ++k) {
    const cagebench::Vec3& a = closed[k];
    const cagebench::Vec3& b = closed[(k + 1) % closed.size()];
    winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
  }
  return std::abs(std::abs(winding) - 2 * M_PI) < 1e-6;
}

void BM_InCollision(benchmark::State& state) {
  cagebench::GripperWorld world(dumbbell(), pr2());
  cagebench::GripperPose pose;
  pose.palm.translation() = cagebench::Vec3(-0.14, 0, 0.15);
  pose.phi = 0.3;
  for (auto _ : state) benchmark::DoNotOptimize(cagebench::in_collision(world, pose));
}
BENCHMARK(BM_InCollision)->Unit(benchmark::kMicrosecond);

void BM_ApproachAndClose(benchmark::State& state) {
  cagebench::GripperWorld world(dumbbell(), pr2());
  const cagebench::Vec3 v1(1, 0, 0), v2(0, 1, 0), target(0, 0, 0.15);
  for (auto _ : state) {
    const auto start = cagebench::collision_free_eef_position(world, v1, v2, target, 0.01);
    const cagebench::MotionResult moved = cagebench::move_until_collision(world, *start, v1, 0.5);
    benchmark::DoNotOptimize(cagebench::close_until_collision(world, moved.pose));
  }
}
BENCHMARK(BM_ApproachAndClose)->Unit(benchmark::kMillisecond);

// Region-based synthesis around a vertical neck (x = y = 0, z in [z0, z1]) over seeds 1..20.
void region_synthesis(benchmark::State& state, const std::string& recipe, double z0, double z1) {
  const cagebench::ProceduralObject object = cagebench::make_procedural(recipe);
  const double neck = object.sizes.at("neck_radius");
  cagebench::GripperWorld world(object.mesh, pr2());
  cagebench::Polyline path;
  for (int k = 0; k <= 4; ++k) path.emplace_back(0, 0, z0 + (z1 - z0) * (0.1 + 0.2 * k));
  std::uint64_t seed = 0;
  double caged = 0, runs = 0, attempts = 0;
  for (auto _ : state) {
    cagebench::SynthesisOptions options;
    options.seed = 1 + seed++ % 20;
    const cagebench::SynthesisResult r = cagebench::region_based_synthesis(
        world, path, {}, [neck](const cagebench::Loop& l) { return winds_around_axis(l, neck); },
        options);
    caged += r.caged;
    attempts += static_cast<double>(r.attempts.size());
    runs += 1;
  }
  state.counters["success_rate"] = caged / runs;
  state.counters["attempts"] = attempts / runs;
}
BENCHMARK_CAPTURE(region_synthesis, dumbbell, "dumbbell", 0.1, 0.2)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(region_synthesis, queen, "queen", 0.1, 0.14)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);

// Loop-based synthesis from a ring of 12 points around the dumbbell's bar.
void BM_LoopSynthesisDumbbell(benchmark::State& state) {
  cagebench::GripperWorld world(dumbbell(), pr2());
  cagebench::Polyline ring;
  for (int k = 0; k < 12; ++k)
    ring.emplace_back(kBarRadius * std::cos(2 * M_PI * k / 12),
                      kBarRadius * std::sin(2 * M_PI * k / 12), 0.15);
  double caged = 0, runs = 0;
  for (auto _ : state) {
    const cagebench::SynthesisResult r = cagebench::loop_based_synthesis(
        world, ring, [](const cagebench::Loop& l) { return winds_around_axis(l, kBarRadius); }, {});
    caged += r.caged;
    runs += 1;
  }
  state.counters["success_rate"] = caged / runs;
}
BENCHMARK(BM_LoopSynthesisDumbbell)->Iterations(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
