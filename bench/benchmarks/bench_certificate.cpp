// Certificates and linking numbers: one certificate for a 100-segment loop and a 100-segment
// neck path on the procedural dumbbell (surface queries prebuilt), certificates for loops of 1e3
// to 1e5 points, the linking number of 100 x 100 segments, and of two 10k-segment polylines.
// Medians are reported.

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/loop_hull.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using cagebench::Polyline;
using cagebench::Vec3;

struct Scene {
  cagebench::SurfaceMesh mesh;
  Vec3 low, high, middle;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.mesh = cagebench::make_procedural("dumbbell").mesh;
    const cagebench::Box box = cagebench::bounding_box(out.mesh);
    const Vec3 c = box.center();
    out.low = Vec3(c.x(), c.y(), box.min.z() + 0.05);
    out.high = Vec3(c.x(), c.y(), box.max.z() - 0.05);
    out.middle = c;
    return out;
  }();
  return s;
}

Polyline circle(const Vec3& centre, double radius, int n) {
  Polyline c;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    c.push_back(centre + radius * Vec3(std::cos(t), std::sin(t), 0));
  }
  return c;
}

cagebench::Neck neck_path(int segments, double d, double epsilon) {
  cagebench::Neck neck;
  for (int i = 0; i <= segments; ++i)
    neck.path.push_back(scene().low + (scene().high - scene().low) * (double(i) / segments));
  neck.d = d;
  neck.epsilon = epsilon;
  return neck;
}

// The neck's claimed sizes: state.range(0) == 0 claims the analytic R and r, a little more than
// the mesh (inscribed in that solid) has, so the first ball tests fail near the surface before a
// fraction is proven; 1 claims 0.9 R and 0.75 r, proven at once.
void BM_CertificateNeck100x100(benchmark::State& state) {
  const cagebench::SurfaceQueries queries(scene().mesh);
  const cagebench::Loop loop = cagebench::plain_loop(circle(scene().middle, 0.02, 100));
  const cagebench::Neck neck =
      state.range(0) == 0 ? neck_path(100, 0.05, 0.015) : neck_path(100, 0.045, 0.01125);
  for (auto _ : state) {
    const cagebench::Certificate c = cagebench::verify_neck(queries, loop, neck);
    if (!c.caged()) state.SkipWithError("expected a cage");
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CertificateNeck100x100)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole certificate against the loop's length: a circle of radius 0.03 about the bar, of
// state.range(0) points (1e3, 1e4, 1e5); near-linear growth (diam(S(l)) by branch and bound, the
// reach on a simplified loop above 2048 segments).
void BM_VerifyNeckLoopLength(benchmark::State& state) {
  const cagebench::SurfaceQueries queries(scene().mesh);
  const cagebench::Loop loop =
      cagebench::plain_loop(circle(scene().middle, 0.03, static_cast<int>(state.range(0))));
  const cagebench::Neck neck = neck_path(40, 0.05, 0.015);
  for (auto _ : state) {
    const cagebench::Certificate c = cagebench::verify_neck(queries, loop, neck);
    if (!c.caged()) state.SkipWithError("expected a cage");
    benchmark::DoNotOptimize(c);
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_VerifyNeckLoopLength)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

void BM_LinkingNumber100x100(benchmark::State& state) {
  const Polyline a = circle(Vec3::Zero(), 1, 100);
  Polyline b;
  for (const Vec3& p : circle(Vec3::Zero(), 1, 100)) b.push_back(Vec3(p.x() + 1, 0, p.y()));
  for (auto _ : state) benchmark::DoNotOptimize(cagebench::linking_number(a, b));
}
BENCHMARK(BM_LinkingNumber100x100)->Unit(benchmark::kMicrosecond);

// Two (2, 2q) torus-link components of 10k segments each, wound 25 times around each other.
void BM_LinkingNumber10kx10k(benchmark::State& state) {
  const int n = 10000, q = 25;
  Polyline a, b;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    for (int k = 0; k < 2; ++k) {
      const double phi = -q * t + M_PI * k;
      const double r = 2 + 0.7 * std::cos(phi);
      (k ? b : a).push_back(Vec3(r * std::cos(t), r * std::sin(t), 0.7 * std::sin(phi)));
    }
  }
  for (auto _ : state) {
    const cagebench::LinkingResult r = cagebench::linking_number(a, b);
    if (r.linking_number != q) state.SkipWithError("wrong linking number");
  }
}
BENCHMARK(BM_LinkingNumber10kx10k)->Unit(benchmark::kMillisecond);

// The parts of a certificate, for reading the total.
void BM_ReachBound100(benchmark::State& state) {
  const cagebench::Loop loop = cagebench::plain_loop(circle(scene().middle, 0.02, 100));
  const cagebench::LoopHull hull(cagebench::loop_points(loop));
  const auto gamma = cagebench::tool_segments(loop);
  for (auto _ : state) benchmark::DoNotOptimize(hull.reach_bound(gamma, 4e-6));
}
BENCHMARK(BM_ReachBound100)->Unit(benchmark::kMicrosecond);

void BM_SurfaceDistanceQuery(benchmark::State& state) {
  const cagebench::SurfaceQueries queries(scene().mesh);
  for (auto _ : state) benchmark::DoNotOptimize(queries.distance(scene().middle));
}
BENCHMARK(BM_SurfaceDistanceQuery)->Unit(benchmark::kMicrosecond);

void BM_SegmentMeetsSurface(benchmark::State& state) {
  const cagebench::SurfaceQueries queries(scene().mesh);
  const Vec3 a = scene().middle + Vec3(0.02, 0, 0), b = scene().middle + Vec3(0.02, 0.001, 0);
  for (auto _ : state) benchmark::DoNotOptimize(queries.segment_meets_surface(a, b));
}
BENCHMARK(BM_SegmentMeetsSurface)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
