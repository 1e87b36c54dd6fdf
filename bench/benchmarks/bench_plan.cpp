// The escape planner's kernels on the dumbbell's certified PR2 cage (`cagebench plan
// scenes/dumbbell.json`): one collision query of the object (a finer mesh of the same solid,
// about 10k triangles) against the gripper's boxes at poses near the start, where the queries
// are hardest (the object within millimetres of the fingers), one clearance query, and the
// states RRTConnect checks per second in a two-second run against the cage. Counters:
// triangles, boxes, the fraction of poses in collision, states per second.

#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/plan/escape_planner.hpp"
#include "cagebench/robots/gripper.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <random>

namespace {

struct Fixture {
  cagebench::PlanBody body;
  cagebench::PlanTools tools;
  std::unique_ptr<cagebench::CollisionWorld> world;
  std::vector<cagebench::Motion> poses;
};

const Fixture& fixture() {
  static const std::unique_ptr<Fixture> f = [] {
    auto f = std::make_unique<Fixture>();
    const cagebench::Scene scene =
        cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json");
    const cagebench::SurfaceMesh mesh = cagebench::scene_object_mesh(scene);
    const cagebench::GripperModel model =
        cagebench::load_gripper(cagebench::default_gripper_path());
    const cagebench::SceneSynthesis synthesis =
        cagebench::synthesize_scene(scene, mesh, model, cagebench::SceneSynthesisOptions{});
    const cagebench::EscapeConfiguration config = cagebench::escape_configuration(synthesis);
    f->tools.boxes = cagebench::gripper_obstacles(model, config.poses);
    f->body.surface = cagebench::make_procedural("dumbbell", scene.object.params, 72).mesh;
    f->world = std::make_unique<cagebench::CollisionWorld>(f->body, f->tools);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> shift(-0.001, 0.001), turn(-0.01, 0.01);
    const cagebench::Vec3 centre = f->world->body_sphere().center;
    for (int i = 0; i < 1024; ++i) {
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(turn(random), cagebench::Vec3::UnitX()) *
                                 Eigen::AngleAxisd(turn(random), cagebench::Vec3::UnitY()) *
                                 Eigen::AngleAxisd(turn(random), cagebench::Vec3::UnitZ()))
                                    .toRotationMatrix();
      cagebench::Motion m = cagebench::Motion::Identity();
      m.linear() = r;
      m.translation() =
          centre - r * centre + cagebench::Vec3(shift(random), shift(random), shift(random));
      f->poses.push_back(m);
    }
    return f;
  }();
  return *f;
}

void collision_query(benchmark::State& state) {
  const Fixture& f = fixture();
  std::size_t i = 0, hits = 0, queries = 0;
  for (auto _ : state) {
    const bool hit = f.world->collides(f.poses[i++ % f.poses.size()]);
    benchmark::DoNotOptimize(hit);
    hits += hit;
    ++queries;
  }
  state.counters["triangles"] = static_cast<double>(f.body.surface.faces.size());
  state.counters["boxes"] = static_cast<double>(f.tools.boxes.size());
  state.counters["colliding"] = queries ? double(hits) / queries : 0;
}
BENCHMARK(collision_query)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();

void clearance_query(benchmark::State& state) {
  const Fixture& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.world->clearance(f.poses[i++ % f.poses.size()]));
}
BENCHMARK(clearance_query)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();

void planner_states_per_second(benchmark::State& state) {
  const Fixture& f = fixture();
  cagebench::PlanOptions options;
  options.time_limit = 2;
  double checked = 0, seconds = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const cagebench::PlanRun run = cagebench::plan_escape_run(*f.world, options, seed++);
    checked += static_cast<double>(run.states_checked);
    seconds += run.seconds;
  }
  state.counters["states_per_second"] = seconds > 0 ? checked / seconds : 0;
}
BENCHMARK(planner_states_per_second)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
