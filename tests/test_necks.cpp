// Neck detection: tetrahedralisation, distance field, the superlevel filtration against GUDHI, and
// the necks of objects whose narrow parts are known analytically.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/features/distance_field.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include "revolved_mesh.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>
#include <gudhi/Persistent_cohomology.h>
#include <gudhi/Simplex_tree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

namespace cagebench {
namespace {

constexpr double kPi = std::numbers::pi;
using test_meshes::revolve;

SurfaceMesh sphere(double r) {
  return revolve([r](double z) { return std::sqrt(std::max(0.0, r * r - z * z)); }, -r, r, 40, 64);
}

// Two balls of radius R joined by a bar of radius r; the balls' surfaces are L apart on the axis.
SurfaceMesh dumbbell(double R, double r, double L) {
  const double c = 0.5 * L + R;  // ball centres at z = +-c
  auto radius = [=](double z) {
    const double ball = std::sqrt(std::max(0.0, R * R - (std::abs(z) - c) * (std::abs(z) - c)));
    return std::max(ball, std::abs(z) <= c ? r : 0.0);
  };
  return revolve(radius, -c - R, c + R, 160, 64);
}

SurfaceMesh torus(double major, double minor, int n = 64, int m = 32) {
  SurfaceMesh t;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * kPi * i / n;
    for (int j = 0; j < m; ++j) {
      const double v = 2 * kPi * j / m;
      t.vertices.push_back({(major + minor * std::cos(v)) * std::cos(u),
                            (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return t;
}

double tet_volume(const TetMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.tets) {
    const Vec3 a = mesh.vertices[t[1]] - mesh.vertices[t[0]];
    const Vec3 b = mesh.vertices[t[2]] - mesh.vertices[t[0]];
    const Vec3 c = mesh.vertices[t[3]] - mesh.vertices[t[0]];
    v += std::abs(a.dot(b.cross(c))) / 6.0;
  }
  return v;
}

TEST(TetMesh, FillsTheSolidWithInteriorVerticesAndBoundaryVerticesOnTheSurface) {
  const SurfaceMesh s = sphere(0.05);
  const TetMesh mesh = tetrahedralize(s, {.cell_size = 0.008});
  ASSERT_GT(mesh.tets.size(), 100u);
  EXPECT_NEAR(tet_volume(mesh), signed_volume(s), 0.03 * signed_volume(s));
  const SurfaceQueries distance(s);
  std::size_t interior = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (mesh.on_boundary[i]) {
      EXPECT_LT(distance.distance(mesh.vertices[i]), 1e-9);
    } else {
      ++interior;
      EXPECT_TRUE(distance.contains(mesh.vertices[i]));
    }
  }
  EXPECT_GT(interior, 50u);
}

TEST(TetMesh, IsDeterministic) {
  const SurfaceMesh s = dumbbell(0.05, 0.015, 0.1);
  const TetMesh a = tetrahedralize(s, {.cell_size = 0.01});
  const TetMesh b = tetrahedralize(s, {.cell_size = 0.01});
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.tets, b.tets);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
}

TEST(TetMesh, WritesTetGenFiles) {
  const TetMesh mesh = tetrahedralize(sphere(0.05), {.cell_size = 0.01});
  const std::string stem = testing::TempDir() + "necks_sphere";
  write_tetgen(mesh, stem);
  std::ifstream node(stem + ".node"), ele(stem + ".ele");
  std::size_t nodes = 0, dimension = 0, attributes = 0, markers = 0, tets = 0, corners = 0;
  std::size_t tet_attributes = 0;
  node >> nodes >> dimension >> attributes >> markers;
  ele >> tets >> corners >> tet_attributes;
  EXPECT_EQ(nodes, mesh.vertices.size());
  EXPECT_EQ(dimension, 3u);
  EXPECT_EQ(markers, 1u);
  EXPECT_EQ(tets, mesh.tets.size());
  EXPECT_EQ(corners, 4u);
  int index = -1, a = -1, b = -1, c = -1, d = -1;
  ele >> index >> a >> b >> c >> d;
  EXPECT_EQ(index, 0);
  const std::array<int, 4> first{a, b, c, d};
  EXPECT_EQ(first, mesh.tets[0]);
}

TEST(TetMesh, BoundaryFacesCloseTheSolidOutward) {
  const SurfaceMesh s = sphere(0.05);
  const TetMesh mesh = tetrahedralize(s, {.cell_size = 0.008});
  const SurfaceMesh boundary = boundary_surface(mesh);
  EXPECT_NEAR(signed_volume(boundary), tet_volume(mesh), 1e-9);
  EXPECT_GT(signed_volume(boundary), 0);
}

TEST(DistanceField, MatchesTheAnalyticDistanceInsideABall) {
  const double R = 0.05;
  const SurfaceMesh s = sphere(R);
  const TetMesh mesh = tetrahedralize(s, {.cell_size = 0.008});
  const std::vector<double> d = distance_field(mesh, SurfaceQueries(s));
  // The polygonal sphere lies inside the true one by at most its chord sagitta.
  const double sagitta = R * (1 - std::cos(kPi / 40));
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double analytic = mesh.on_boundary[i] ? 0.0 : R - mesh.vertices[i].norm();
    EXPECT_NEAR(d[i], analytic, sagitta + 1e-9);
  }
}

TEST(SurfaceQueries, SegmentMinimumIsTheDistanceBetweenSegmentAndSurface) {
  const double R = 0.05;
  const SurfaceQueries distance(sphere(R));
  // Inside a convex polytope the distance is the least of the face planes' (each linear along a
  // segment), so a chord's minimum is at one of its ends.
  const Vec3 a(-0.03, 0, 0.02), b(0.03, 0, 0.025);
  EXPECT_NEAR(distance.min_distance_along(a, b),
              std::min(distance.distance(a), distance.distance(b)), 1e-15);
  // A segment leaving the ball passes through the surface: minimum 0.
  EXPECT_EQ(distance.min_distance_along(Vec3(0, 0, 0), Vec3(0.08, 0, 0)), 0);
  // A line outside the ball at distance D from the centre comes within D - R of the true sphere,
  // and of the polygonal one no nearer, at most a chord's sagitta farther; its ends are far off.
  const double D = 0.07, sagitta = R * (1 - std::cos(kPi / 40));
  const Vec3 p(-0.1, 0.01, D), q(0.1, 0.01, D);
  const double m = distance.min_distance_along(p, q);
  const double nearest = std::hypot(0.01, D) - R;
  EXPECT_GE(m, nearest - 1e-12);
  EXPECT_LE(m, nearest + sagitta);
  EXPECT_GT(std::min(distance.distance(p), distance.distance(q)), m + 0.04);
  // A polyline's minimum is its least segment's.
  EXPECT_DOUBLE_EQ(distance.min_distance_along(Polyline{a, b, p}),
                   std::min(distance.min_distance_along(a, b), distance.min_distance_along(b, p)));
}

TEST(SurfaceQueries, ClimbReachesTheCentreOfABall) {
  const double R = 0.05;
  const SurfaceQueries distance(sphere(R));
  const Polyline climb = distance.climb(Vec3(0.02, -0.01, 0.015), 1e-6);
  ASSERT_GE(climb.size(), 2u);
  EXPECT_LT(climb.back().norm(), 2e-3);
  for (std::size_t i = 1; i < climb.size(); ++i)
    EXPECT_GT(distance.distance(climb[i]), distance.distance(climb[i - 1]));
}

// 0-dimensional persistence of the lower-star filtration of -value on the vertex-edge graph,
// computed by GUDHI: (birth, death) of the superlevel filtration, finite pairs only, sorted.
std::vector<std::pair<double, double>> gudhi_pairs(const TetMesh& mesh,
                                                   const std::vector<double>& value,
                                                   std::size_t* essential) {
  using Tree = Gudhi::Simplex_tree<>;
  Tree tree;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    tree.insert_simplex({static_cast<int>(v)}, -value[v]);
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& t : mesh.tets) {
    for (const auto& e : kEdges) {
      const int a = t[e[0]], b = t[e[1]];
      tree.insert_simplex({a, b}, std::max(-value[a], -value[b]));
    }
  }
  tree.initialize_filtration();
  Gudhi::persistent_cohomology::Persistent_cohomology<Tree, Gudhi::persistent_cohomology::Field_Zp>
      cohomology(tree);
  cohomology.init_coefficients(2);
  cohomology.compute_persistent_cohomology(0.0);
  std::vector<std::pair<double, double>> pairs;
  *essential = 0;
  for (const auto& [birth, death] : cohomology.intervals_in_dimension(0)) {
    if (std::isinf(death))
      ++*essential;
    else
      pairs.emplace_back(-birth, -death);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Returns the number of pairs compared.
std::size_t expect_same_persistence_as_gudhi(const TetMesh& mesh,
                                             const std::vector<double>& value) {
  const SuperlevelFiltration ours = superlevel_filtration(mesh.vertices.size(), mesh.tets, value);
  std::size_t gudhi_essential = 0;
  const auto theirs = gudhi_pairs(mesh, value, &gudhi_essential);
  std::vector<std::pair<double, double>> mine;
  for (const auto& p : ours.pairs) mine.emplace_back(p.birth, p.death);
  std::sort(mine.begin(), mine.end());
  EXPECT_EQ(ours.essential.size(), gudhi_essential);
  EXPECT_EQ(mine.size(), theirs.size());
  if (mine.size() != theirs.size()) return 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    EXPECT_EQ(mine[i].first, theirs[i].first) << i;
    EXPECT_EQ(mine[i].second, theirs[i].second) << i;
  }
  return mine.size();
}

TEST(SuperlevelFiltration, PairsEqualGudhiOnTheDistanceField) {
  std::size_t compared = 0;
  for (const SurfaceMesh& s : {sphere(0.05), dumbbell(0.05, 0.015, 0.1), torus(0.06, 0.02)}) {
    const TetMesh mesh = tetrahedralize(s, {.cell_size = 0.008});
    compared += expect_same_persistence_as_gudhi(mesh, distance_field(mesh, SurfaceQueries(s)));
  }
  EXPECT_GT(compared, 3u);
}

TEST(SuperlevelFiltration, PairsEqualGudhiWithTiesAndSeveralComponents) {
  // Two separate balls and values quantised to a few levels (many ties).
  SurfaceMesh two = sphere(0.03);
  SurfaceMesh other = sphere(0.02);
  const int offset = static_cast<int>(two.vertices.size());
  for (const Vec3& p : other.vertices) two.vertices.push_back(p + Vec3(0.1, 0, 0));
  for (const auto& f : other.faces)
    two.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const TetMesh mesh = tetrahedralize(two, {.cell_size = 0.006});
  std::vector<double> value(mesh.vertices.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    value[i] = std::round(8 * (std::sin(200 * p.x()) + std::cos(170 * p.y()) + p.z() * 30)) / 8;
  }
  EXPECT_GT(expect_same_persistence_as_gudhi(mesh, value), 3u);
  EXPECT_EQ(superlevel_filtration(mesh.vertices.size(), mesh.tets, value).essential.size(), 2u);
}

TEST(SuperlevelFiltration, ForestPathIsMaximin) {
  // On a path graph 0-1-2-3 plus a detour through vertex 4: the forest keeps the better route.
  const std::vector<std::array<int, 4>> tets = {{0, 1, 4, 4}, {1, 2, 4, 4}, {2, 3, 3, 3}};
  const std::vector<double> value = {5, 1, 4, 3, 2};
  const SuperlevelFiltration f = superlevel_filtration(5, tets, value);
  ASSERT_EQ(f.pairs.size(), 1u);
  EXPECT_EQ(f.pairs[0].birth_vertex, 2);
  EXPECT_EQ(f.pairs[0].elder_vertex, 0);
  EXPECT_EQ(f.pairs[0].death_vertex, 4);  // 0-4-2 beats 0-1-2
  EXPECT_EQ(f.pairs[0].death, 2);
}

TEST(Necks, DumbbellHasOneNeckAcrossItsBar) {
  const ProceduralObject dumbbell = make_procedural("dumbbell");
  const double R = dumbbell.params.at("R"), r = dumbbell.params.at("r");
  ASSERT_EQ(R, 0.05);
  ASSERT_EQ(r, 0.015);
  std::vector<std::pair<Stage, StageEvent>> events;
  const NeckReport report =
      find_necks(dumbbell.mesh, {}, [&](Stage stage, StageEvent event, std::size_t index) {
        EXPECT_EQ(index, 0u);
        events.emplace_back(stage, event);
      });
  // The stages are reported in the order they run, each left before the next begins.
  const std::vector<std::pair<Stage, StageEvent>> expected{
      {Stage::kTetrahedralisation, StageEvent::kBegin},
      {Stage::kTetrahedralisation, StageEvent::kEnd},
      {Stage::kDistanceField, StageEvent::kBegin},
      {Stage::kDistanceField, StageEvent::kEnd},
      {Stage::kNeckSearch, StageEvent::kBegin},
      {Stage::kNeckSearch, StageEvent::kEnd}};
  EXPECT_EQ(events, expected);
  ASSERT_EQ(report.necks.size(), 1u);
  const Neck& neck = report.necks[0];
  EXPECT_NEAR(neck.d, R, 0.05 * R);
  EXPECT_NEAR(neck.epsilon, r, 0.1 * r);
  EXPECT_GT(neck.d, neck.epsilon);
  EXPECT_NEAR(neck.persistence, R - r, 0.3 * (R - r));
  // The balls are centred on the z axis at R and R + 2R + L: the path runs from one to the other
  // through the bar's mid-plane.
  const Box box = bounding_box(dumbbell.mesh);
  const double mid = box.center().z();
  EXPECT_LT(std::min(neck.path.front().z(), neck.path.back().z()), mid - 0.05);
  EXPECT_GT(std::max(neck.path.front().z(), neck.path.back().z()), mid + 0.05);
  const SurfaceQueries distance(dumbbell.mesh);
  for (const Vec3& p : neck.path) EXPECT_TRUE(distance.contains(p));
  // The certified epsilon holds along the whole path.
  EXPECT_GE(distance.min_distance_along(neck.path), neck.epsilon - 0.1 * r);
  EXPECT_GT(report.tet_vertices, report.surface_vertices);
  EXPECT_GT(report.surface_vertices, 0u);
}

// The path point nearest to the surface.
Vec3 narrowest_point(const Neck& neck, const SurfaceQueries& distance) {
  Vec3 best = neck.path.front();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : neck.path) {
    const double d = distance.distance(p);
    if (d < lowest) lowest = d, best = p;
  }
  return best;
}

TEST(Necks, QueenHasOneNeckAtTheWaist) {
  const ProceduralObject queen = make_procedural("queen");
  const double rw = queen.sizes.at("waist_radius");
  const double w0 = queen.sizes.at("waist_bottom"), w1 = queen.sizes.at("waist_top");
  const NeckReport report = find_necks(queen.mesh);
  ASSERT_EQ(report.necks.size(), 1u);
  const Neck& neck = report.necks[0];
  EXPECT_NEAR(neck.epsilon, rw, 0.1 * rw);
  EXPECT_GT(neck.d, 1.5 * neck.epsilon);
  // One end below the waist (in the base), one above (in the crown), narrowest in the waist
  // (its fillets are rw long).
  EXPECT_LT(std::min(neck.path.front().z(), neck.path.back().z()), w0);
  EXPECT_GT(std::max(neck.path.front().z(), neck.path.back().z()), w1);
  const Vec3 narrow = narrowest_point(neck, SurfaceQueries(queen.mesh));
  EXPECT_GT(narrow.z(), w0 - rw);
  EXPECT_LT(narrow.z(), w1 + rw);
}

TEST(Necks, NoNeckInATorusOrABottle) {
  for (const std::string recipe : {"torus", "bottle"}) {
    const NeckReport report = find_necks(make_procedural(recipe).mesh);
    EXPECT_TRUE(report.necks.empty()) << recipe << ": " << report.necks.size() << " necks";
    EXPECT_GT(report.max_distance, 0) << recipe;
  }
}

// The libcgal-demo bear, 1.671 tall along y in its own coordinates: its head is the ball around
// (-0.03, 0.54, -0.01), its torso the one around (0.03, -0.18, -0.02), and they meet at the neck
// around y = 0.24 (found by inspecting the mesh). The test scales it to 0.4 m about the origin.
TEST(Necks, BearHasANeckBetweenHeadAndTorso) {
  SurfaceMesh bear = read_mesh(packaged_mesh("bear.off"));
  const double scale = 0.4 / bounding_box(bear).size().y();
  for (Vec3& p : bear.vertices) p *= scale;
  const NeckReport report = find_necks(bear);
  ASSERT_FALSE(report.necks.empty());
  bool found = false;
  for (std::size_t i = 0; i < report.necks.size(); ++i) {
    const Neck& neck = report.necks[i];
    const double y0 = neck.path.front().y() / scale, y1 = neck.path.back().y() / scale;
    const double head = std::max(y0, y1), torso = std::min(y0, y1);
    const Vec3 merge = report.details[i].merge_point / scale;
    if (head > 0.4 && head < 0.7 && torso > -0.4 && torso < 0.0 && merge.y() > 0.1 &&
        merge.y() < 0.4 && std::abs(merge.x()) < 0.15 && std::abs(merge.z()) < 0.15) {
      found = true;
      EXPECT_GT(neck.d, neck.epsilon);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Necks, NoNeckInABall) {
  for (const SurfaceMesh& s : {sphere(0.05)}) {
    const NeckReport report = find_necks(s);
    EXPECT_TRUE(report.necks.empty()) << report.necks.size() << " d " << report.necks[0].d;
  }
}

TEST(Necks, OpenSurfaceIsRefused) {
  SurfaceMesh s = sphere(0.05);
  s.faces.pop_back();
  EXPECT_THROW(find_necks(s), InputError);
}

TEST(Necks, SelfIntersectingSurfaceIsRefused) {
  SurfaceMesh s = sphere(0.05);
  const SurfaceMesh other = sphere(0.05);
  const int offset = static_cast<int>(s.vertices.size());
  for (const Vec3& p : other.vertices) s.vertices.push_back(p + Vec3(0.03, 0, 0));
  for (const auto& f : other.faces)
    s.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  EXPECT_THROW(find_necks(s), InputError);
}

// Runs the cagebench program; returns its exit code and its standard output.
int run(const std::string& arguments, std::string* output) {
  const std::string command = std::string(CAGEBENCH_BINARY) + " " + arguments + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  char buffer[4096];
  output->clear();
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe.get()))
    output->append(buffer, n);
  const int status = pclose(pipe.release());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(NecksCommand, JsonReportReadsBackAsANeck) {
  std::string out;
  ASSERT_EQ(
      run("necks " + std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json --json", &out), 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j.at("necks").size(), 1u);
  const Neck neck = neck_from_json(j, "report");
  EXPECT_NEAR(neck.d, 0.05, 0.0025);
  EXPECT_GT(j.at("tet_vertices").get<int>(), j.at("surface_vertices").get<int>());
  EXPECT_TRUE(j.at("timing_ms").contains("distance_field"));
  EXPECT_EQ(j.at("necks")[0].at("ends").size(), 2u);
}

// A neck file of the wrong shape is an InputError naming the file and the field.
TEST(NeckFiles, MistakesNameTheField) {
  auto error_of = [](const char* text) {
    try {
      neck_from_json(nlohmann::json::parse(text), "necks.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(R"({"necks": [5]})"), "necks.json: necks[0]: expected an object");
  EXPECT_EQ(error_of(R"({"necks": [{}]})"), "necks.json: necks[0].path: missing");
  EXPECT_EQ(error_of(R"({"necks": []})"), "necks.json: necks: has 0 entries, no entry 0");
  EXPECT_EQ(error_of(R"({"necks": 5})"), "necks.json: necks: expected an array");
  EXPECT_EQ(error_of(R"([1])"), "necks.json: expected an object");
  EXPECT_EQ(error_of(R"({"path": [[0, 0, 0], [1, 0, 0]], "d": "wide", "epsilon": 0})"),
            "necks.json: d: expected a number in (0, 1e6], got \"wide\"");
  // Lengths out of range are refused, not certified.
  EXPECT_EQ(error_of(R"({"path": [[0, 0, 0], [1, 0, 0]], "d": -1, "epsilon": -2})"),
            "necks.json: d: expected a number in (0, 1e6], got -1");
  EXPECT_EQ(error_of(R"({"path": [[0, 0, 0], [1, 0, 0]], "d": 1, "epsilon": -2})"),
            "necks.json: epsilon: expected a number in [0, 1e6], got -2");
  EXPECT_EQ(error_of(R"({"necks": [{"path": [[0, 0, 0], [1, 0, 0]], "d": 1e300, "epsilon": 0}]})"),
            "necks.json: necks[0].d: expected a number in (0, 1e6], got 1e+300");
  EXPECT_EQ(error_of(R"({"path": [[0, 0, 0], [1, 0]], "d": 1, "epsilon": 0})"),
            "necks.json: path[1]: expected 3 numbers");
  EXPECT_EQ(error_of(R"({"path": [[0, 0, 0]], "d": 1, "epsilon": 0})"),
            "necks.json: path: expected at least 2 points");
}

TEST(NecksCommand, OpenMeshIsBadInput) {
  SurfaceMesh s = sphere(0.05);
  s.faces.pop_back();
  const std::string path = testing::TempDir() + "open_sphere.off";
  write_mesh(path, s);
  std::string out;
  EXPECT_EQ(run("necks " + path, &out), 2);
}

}  // namespace
}  // namespace cagebench
