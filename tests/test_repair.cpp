// Making flawed meshes solid: overlapping shells, a folded (self-intersecting) fan, a missing cap,
// an inverted shell, a mesh in millimetres; the deviation the repair reports, and the dumbbell's
// neck found again on its repaired three-shell version.

#include "cagebench/base/error.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/mesh/io.hpp"
#include "cli_runner.hpp"

#include "revolved_mesh.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

namespace cagebench {
namespace {

constexpr double kPi = std::numbers::pi;

SurfaceMesh append(SurfaceMesh a, const SurfaceMesh& b) {
  const int offset = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return a;
}

// A closed outward UV sphere: `rings` rings evenly spaced in the polar angle.
SurfaceMesh sphere(const Vec3& centre, double radius, int rings = 24, int segments = 48) {
  SurfaceMesh m = test_meshes::revolve(
      [radius](double z) { return std::sqrt(std::max(0.0, radius * radius - z * z)); }, -radius,
      radius, rings, segments);
  for (Vec3& v : m.vertices) v += centre;
  return m;
}

// A closed outward cylinder about z from z0 to z1 (caps fanned from their centres); without
// `top_cap` the top is left open.
SurfaceMesh cylinder(double radius, double z0, double z1, bool top_cap = true, int segments = 48,
                     int stacks = 12) {
  SurfaceMesh m;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * kPi * j / segments;
      m.vertices.push_back(
          {radius * std::cos(a), radius * std::sin(a), z0 + (z1 - z0) * i / stacks});
    }
  auto id = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.push_back({0, 0, z0});
  for (int j = 0; j < segments; ++j) m.faces.push_back({bottom, id(0, j + 1), id(0, j)});
  if (top_cap) {
    const int top = static_cast<int>(m.vertices.size());
    m.vertices.push_back({0, 0, z1});
    for (int j = 0; j < segments; ++j) m.faces.push_back({top, id(stacks, j), id(stacks, j + 1)});
  }
  return m;
}

SurfaceMesh torus(double major, double minor, int n = 64, int m = 24) {
  SurfaceMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * kPi * i / n, v = 2 * kPi * j / m;
      t.vertices.push_back({(major + minor * std::cos(v)) * std::cos(u),
                            (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v)});
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// Balls of radius R at z = +-c (c = R + L/2) and a bar of radius r from one centre to the other:
// three closed shells, the bar's ends inside the balls.
constexpr double kBall = 0.05, kBar = 0.015, kGap = 0.1;
SurfaceMesh three_shell_dumbbell(double scale = 1) {
  const double c = kBall + kGap / 2;
  SurfaceMesh m = sphere({0, 0, -c}, kBall);
  m = append(m, sphere({0, 0, c}, kBall));
  m = append(m, cylinder(kBar, -c, c));
  for (Vec3& v : m.vertices) v *= scale;
  return m;
}

IntakeResult repaired(const SurfaceMesh& mesh, RepairMode mode = RepairMode::kAuto) {
  return intake_mesh(mesh, IntakeOptions{mode, kDefaultRepairTolerance}, "test mesh");
}

void expect_solid(const SurfaceMesh& mesh) {
  const MeshReport report = analyze_mesh(mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_TRUE(report.outward);
  EXPECT_FALSE(report.self_intersecting);
  EXPECT_TRUE(is_solid_surface(report));
}

TEST(Repair, LeavesASolidMeshAsItIs) {
  const SurfaceMesh ball = sphere(Vec3::Zero(), 0.05);
  const IntakeResult result = repaired(ball);
  EXPECT_EQ(result.report.kind, IntakeKind::kAsIs);
  EXPECT_TRUE(result.report.steps.empty());
  EXPECT_EQ(result.mesh.faces, ball.faces);
}

TEST(Repair, JoinsThreeOverlappingShellsAndTheNeckIsFoundAgain) {
  const SurfaceMesh shells = three_shell_dumbbell();
  ASSERT_TRUE(analyze_mesh(shells).self_intersecting);
  EXPECT_THROW(intake_mesh(shells, IntakeOptions{RepairMode::kNever}, "dumbbell"), InputError);

  const IntakeResult result = repaired(shells);
  expect_solid(result.mesh);
  EXPECT_EQ(result.report.kind, IntakeKind::kRepaired);
  ASSERT_EQ(result.report.steps.size(), 1u);
  EXPECT_EQ(result.report.steps[0], "joined 3 overlapping shells into one (union)");
  EXPECT_LE(result.report.deviation.relative, 1e-6);
  EXPECT_EQ(analyze_mesh(result.mesh).components, 1u);

  // The solid's volume: two balls and the bar between their surfaces (the mesh is a polyhedron
  // inscribed in the analytic solid, so a few percent below).
  const double c = kBall + kGap / 2;
  const double cap = kBall - std::sqrt(kBall * kBall - kBar * kBar);
  const double cap_volume = kPi * cap * cap * (3 * kBall - cap) / 3;
  const double volume = 2 * (4.0 / 3 * kPi * std::pow(kBall, 3) - cap_volume) +
                        kPi * kBar * kBar * (2 * c - 2 * (kBall - cap));
  EXPECT_NEAR(signed_volume(result.mesh), volume, 0.03 * volume);

  const NeckReport necks = find_necks(result.mesh, NeckOptions{});
  ASSERT_FALSE(necks.necks.empty());
  const Neck& neck = necks.necks.front();
  EXPECT_NEAR(neck.epsilon, kBar, 0.05 * kBar);
  EXPECT_NEAR(neck.d, kBall, 0.05 * kBall);
}

TEST(Repair, WorksTheSameInMillimetres) {
  const IntakeResult metres = repaired(three_shell_dumbbell());
  const IntakeResult millimetres = repaired(three_shell_dumbbell(1000));
  expect_solid(millimetres.mesh);
  EXPECT_EQ(millimetres.report.steps.size(), metres.report.steps.size());
  EXPECT_NEAR(signed_volume(millimetres.mesh), 1e9 * signed_volume(metres.mesh),
              1e-6 * 1e9 * signed_volume(metres.mesh));
  EXPECT_NEAR(millimetres.report.deviation.relative, metres.report.deviation.relative, 1e-6);
}

TEST(Repair, JoinsTwelveOverlappingShells) {
  SurfaceMesh shells;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * kPi * k / 12;
    shells = append(shells, sphere({0.1 * std::cos(a), 0.1 * std::sin(a), 0}, 0.04, 12, 24));
  }
  const IntakeResult result = repaired(shells);
  expect_solid(result.mesh);
  EXPECT_LE(result.report.deviation.relative, kDefaultRepairTolerance);
  const MeshReport report = analyze_mesh(result.mesh);
  EXPECT_EQ(report.components, 1u);
}

TEST(Repair, ResolvesAFoldedFanOfATorus) {
  SurfaceMesh folded = torus(0.06, 0.02);
  // Vertex (i = 10, j = 6) sits on the torus's top; moving it past its neighbour two steps along
  // u folds its fan of triangles over the neighbouring ones.
  const int m = 24;
  folded.vertices[10 * m + 6] = folded.vertices[12 * m + 6] + Vec3(0, 0, 1e-4);
  ASSERT_TRUE(analyze_mesh(folded).self_intersecting);
  const IntakeResult result = repaired(folded);
  expect_solid(result.mesh);
  EXPECT_EQ(result.report.kind, IntakeKind::kRepaired);
  EXPECT_LE(result.report.deviation.relative, kDefaultRepairTolerance);
  EXPECT_GT(result.report.deviation.hausdorff, 0);
  // Still a torus: genus one (Euler characteristic 0).
  const MeshReport report = analyze_mesh(result.mesh);
  EXPECT_EQ(static_cast<long>(report.vertices) - static_cast<long>(report.faces) / 2, 0);
}

TEST(Repair, FillsAMissingCap) {
  const SurfaceMesh open = cylinder(0.03, 0, 0.12, false);
  ASSERT_FALSE(analyze_mesh(open).closed);
  const IntakeResult result = repaired(open);
  expect_solid(result.mesh);
  ASSERT_FALSE(result.report.steps.empty());
  EXPECT_NE(result.report.steps.back().find("filled 1 hole"), std::string::npos)
      << result.report.steps.back();
  EXPECT_LE(result.report.deviation.relative, 1e-6);
  const double volume = kPi * 0.03 * 0.03 * 0.12 * (48 / (2 * kPi)) * std::sin(2 * kPi / 48);
  EXPECT_NEAR(signed_volume(result.mesh), volume, 1e-6 * volume);
}

TEST(Repair, TurnsAnInvertedShellOutward) {
  SurfaceMesh inverted = sphere(Vec3::Zero(), 0.05);
  for (auto& f : inverted.faces) std::swap(f[1], f[2]);
  ASSERT_FALSE(analyze_mesh(inverted).outward);
  const IntakeResult result = repaired(inverted);
  expect_solid(result.mesh);
  EXPECT_LE(result.report.deviation.hausdorff, 1e-12);
  EXPECT_NEAR(signed_volume(result.mesh), -signed_volume(inverted), 1e-12);
}

TEST(Repair, RefusesASingleSideAndNamesTheHole) {
  // A hemisphere shell: one side of an object, with a hole as wide as the object.
  SurfaceMesh half = sphere(Vec3::Zero(), 0.05);
  std::vector<std::array<int, 3>> kept;
  for (const auto& f : half.faces)
    if (half.vertices[f[0]].z() <= 1e-9 && half.vertices[f[1]].z() <= 1e-9 &&
        half.vertices[f[2]].z() <= 1e-9)
      kept.push_back(f);
  half.faces = kept;
  try {
    repaired(half);
    FAIL() << "a hemisphere was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is one side of an object"), std::string::npos)
        << e.what();
  }
}

TEST(Repair, RefusesWhenTheDeviationExceedsTheTolerance) {
  SurfaceMesh folded = torus(0.06, 0.02);
  folded.vertices[10 * 24 + 6] = folded.vertices[12 * 24 + 6] + Vec3(0, 0, 1e-4);
  try {
    intake_mesh(folded, IntakeOptions{RepairMode::kAuto, 1e-6}, "torus");
    FAIL() << "a wrap within 1e-6 of the diagonal";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--repair-tolerance"), std::string::npos) << message;
    EXPECT_NE(message.find("torus: the repair moves the surface by"), std::string::npos) << message;
  }
}

TEST(RepairCli, TheToleranceSuggestionWorksWhenFollowed) {
  using cagebench::testing::run_cagebench;
  using cagebench::testing::shell_quote;
  SurfaceMesh folded = torus(0.06, 0.02);
  folded.vertices[10 * 24 + 6] = folded.vertices[12 * 24 + 6] + Vec3(0, 0, 1e-4);
  const std::string dir = cagebench::testing::fresh_temp_dir("repair_cli");
  const std::string in = dir + "/folded.off", out = dir + "/repaired.off";
  write_mesh(in, folded);

  const auto strict = run_cagebench("info --repair --repair-tolerance 1e-6 --out " +
                                    shell_quote(out) + " " + shell_quote(in));
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(std::count(strict.err.begin(), strict.err.end(), '\n'), 1) << strict.err;
  ASSERT_NE(strict.err.find("--repair-tolerance"), std::string::npos) << strict.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto loose = run_cagebench("info --json --repair --repair-tolerance 0.05 --out " +
                                   shell_quote(out) + " " + shell_quote(in));
  ASSERT_EQ(loose.exit_code, 0) << loose.err;
  const auto j = nlohmann::json::parse(loose.out);
  EXPECT_TRUE(j["repair"]["report"]["solid"]);
  EXPECT_GT(j["repair"]["hausdorff"].get<double>(), 0);
  EXPECT_LE(j["repair"]["hausdorff_relative"].get<double>(), 0.05);
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(SurfaceDeviation, IsTheOffsetOfAnInflatedSphere) {
  const SurfaceMesh inner = sphere(Vec3::Zero(), 0.05, 48, 96);
  const SurfaceMesh outer = sphere(Vec3::Zero(), 0.051, 48, 96);
  const SurfaceDeviation deviation = surface_deviation(inner, outer);
  EXPECT_NEAR(deviation.hausdorff, 0.001, 0.0002);
  const SurfaceDeviation shrunk = surface_deviation(outer, inner);
  EXPECT_NEAR(shrunk.hausdorff, 0.001, 0.0002);
}

}  // namespace
}  // namespace cagebench
