// Certified cage synthesis per scene and method: the candidate features are detected once per
// scene (timed apart), then the region-based (Algorithms 5, 6) and loop-based (Algorithm 4)
// methods run for seeds 1..20. Reported per scene and method: the median wall time per certified
// cage (seconds, successful seeds only: approach, close and certify, every attempt), the success
// rate over the 20 seeds and the median number of attempts.

#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/cageability.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct PreparedScene {
  cagebench::Scene scene;
  cagebench::SurfaceMesh mesh;
  std::vector<cagebench::CagingFeature> features;
  double features_ms = 0;
};

const cagebench::GripperModel& pr2() {
  static const cagebench::GripperModel model =
      cagebench::load_gripper(cagebench::default_gripper_path());
  return model;
}

const PreparedScene& prepared(const std::string& name) {
  static std::map<std::string, PreparedScene> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  PreparedScene p;
  p.scene = cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + name + ".json");
  p.mesh = cagebench::scene_object_mesh(p.scene);
  const auto t0 = std::chrono::steady_clock::now();
  p.features =
      cagebench::detect_caging_features(p.mesh, cagebench::scene_feature_search(p.scene, pr2()));
  p.features_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return cache.emplace(name, std::move(p)).first->second;
}

void BM_Synthesis(benchmark::State& state, const std::string& scene_name,
                  const std::string& method) {
  const PreparedScene& p = prepared(scene_name);
  if (p.features.empty()) {
    state.SkipWithError("no feature");
    return;
  }
  const cagebench::SynthesisMethod synthesis_method =
      cagebench::synthesis_method_from_string(method);
  constexpr int kSeeds = 20;
  std::vector<double> seconds, attempts;
  for (auto _ : state) {
    seconds.clear();
    attempts.clear();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      cagebench::SceneSynthesisOptions options;
      options.method = synthesis_method;
      options.seed = seed;
      const cagebench::SceneSynthesis s =
          cagebench::synthesize_features(p.scene, p.mesh, pr2(), p.features, options);
      if (s.synthesis.result.caged) {
        seconds.push_back(s.synthesis_ms / 1000);
        attempts.push_back(static_cast<double>(s.synthesis.result.attempts.size()));
      }
    }
  }
  const double rate = static_cast<double>(seconds.size()) / kSeeds;
  state.counters["median_s_per_cage"] = median(seconds);
  state.counters["success_rate"] = rate;
  state.counters["median_attempts"] = median(attempts);
  state.counters["features_ms"] = p.features_ms;
  std::printf(
      "%s %s: %zu/%d seeds caged (%.0f %%), median %.3f s per certified cage, median %.0f "
      "attempts (features %.0f ms, once)\n",
      scene_name.c_str(), method.c_str(), seconds.size(), kSeeds, 100 * rate, median(seconds),
      median(attempts), p.features_ms);
}

// The cageability check alone for one PR2 hand at a neck's epsilon (metres, from the range):
// a thin neck passes at once, a thick one is ruled out after the whole branch and bound.
void BM_Cageability(benchmark::State& state) {
  const double epsilon = static_cast<double>(state.range(0)) / 1000;
  for (auto _ : state) benchmark::DoNotOptimize(cagebench::check_cageability(pr2(), epsilon, 1));
}
BENCHMARK(BM_Cageability)->Arg(4)->Arg(20)->Arg(45)->Arg(80)->Unit(benchmark::kMillisecond);

// The whole synthesis of a scene the cageability check rules out (proven epsilon, check; no
// search): its median time in milliseconds.
void BM_RuledOutScene(benchmark::State& state) {
  const PreparedScene& p = prepared("dumbbell_thick");
  for (auto _ : state) {
    const cagebench::SceneSynthesis s =
        cagebench::synthesize_features(p.scene, p.mesh, pr2(), p.features, {});
    if (!s.synthesis.result.attempts.empty()) state.SkipWithError("searched");
    state.SetIterationTime(s.synthesis_ms / 1000);
  }
}
BENCHMARK(BM_RuledOutScene)->UseManualTime()->Iterations(10)->Unit(benchmark::kMillisecond);

#define SYNTH_BENCHMARK(scene, method)                                                         \
  BENCHMARK_CAPTURE(BM_Synthesis, scene##_##method, std::string(#scene), std::string(#method)) \
      ->Iterations(1)                                                                          \
      ->Unit(benchmark::kSecond)

SYNTH_BENCHMARK(dumbbell, region);
SYNTH_BENCHMARK(dumbbell, loop);
SYNTH_BENCHMARK(queen, region);
SYNTH_BENCHMARK(queen, loop);
SYNTH_BENCHMARK(monitor_two_hands, region);
SYNTH_BENCHMARK(monitor_two_hands, loop);
SYNTH_BENCHMARK(bear_synth, region);
SYNTH_BENCHMARK(bear_synth, loop);

}  // namespace

BENCHMARK_MAIN();
