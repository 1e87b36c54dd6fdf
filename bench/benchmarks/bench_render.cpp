// Off-screen rendering speed: a 1024x768 image of a 30,000-triangle scene (an object with a path
// inside, a loop with gaps and gripper boxes), with 1 and 4 views and 2x2 supersampling.

#include "cagebench/render/render.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using cagebench::Vec3;
namespace render = cagebench::render;

// A torus with `around` x `tube` quads: 2 * around * tube triangles.
cagebench::SurfaceMesh torus(double big, double small, int around, int tube) {
  cagebench::SurfaceMesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * M_PI * i / around, v = 2 * M_PI * j / tube;
      m.vertices.emplace_back((big + small * std::cos(v)) * std::cos(u),
                              (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
    }
  auto at = [&](int i, int j) { return (i % around) * tube + (j % tube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

render::RenderScene scene_30k() {
  render::RenderScene scene;
  scene.object = torus(0.1, 0.03, 150, 100);  // 30,000 triangles
  cagebench::Polyline core;
  for (int i = 0; i <= 100; ++i)
    core.emplace_back(0.1 * std::cos(M_PI * i / 100), 0.1 * std::sin(M_PI * i / 100), 0);
  scene.paths.push_back({core, {0.85f, 0.1f, 0.1f, 1}, 3, true});
  render::LoopDrawing loop;
  cagebench::Polyline a, b;
  for (int i = 0; i <= 20; ++i) {
    const double v = M_PI * (0.1 + 0.8 * i / 20);
    a.emplace_back(0.1 + 0.04 * std::cos(v), 0, 0.04 * std::sin(v));
    b.emplace_back(0.1 - 0.04 * std::cos(v), 0, -0.04 * std::sin(v));
  }
  loop.loop.tools = {a, b};
  loop.tool_colour = {0.1f, 0.3f, 0.9f, 1};
  loop.gap_colour = {0.1f, 0.7f, 0.15f, 1};
  scene.loops.push_back(loop);
  for (int k = 0; k < 6; ++k)
    scene.boxes.push_back({Vec3(0.1, 0.02 * k - 0.05, 0.07),
                           Eigen::Matrix3d::Identity(),
                           Vec3(0.01, 0.008, 0.02),
                           {0.55f, 0.6f, 0.65f, 1}});
  scene.caption = {"object torus (30000 faces)", "verdict caged (Theorem 15)",
                   "d 0.03  epsilon 0.03  diam_S 0.08  gap 0.02"};
  return scene;
}

void BM_Render30kTriangles(benchmark::State& state) {
  const render::RenderScene scene = scene_30k();
  render::RenderOptions options;
  options.width = 1024;
  options.height = 768;
  options.views = int(state.range(0));
  options.supersample = int(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(render::render_scene(scene, options));
  state.SetLabel(std::to_string(scene.object.faces.size()) + " triangles");
}
BENCHMARK(BM_Render30kTriangles)
    ->ArgNames({"views", "supersample"})
    ->Args({1, 2})
    ->Args({4, 2})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_EncodePng1024x768(benchmark::State& state) {
  const render::Image image = render::render_scene(scene_30k(), {});
  for (auto _ : state) benchmark::DoNotOptimize(render::encode_png(image));
}
BENCHMARK(BM_EncodePng1024x768)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
