// Caging loops on the surface (Algorithm 3): around the dumbbell's bar, the queen's waist and the
// bear's neck, certified, and short compared with a brute-force search for verifying loops.

#include "cagebench/bench/names.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <queue>

namespace {

using namespace cagebench;

// The neck path closed far outside any loop near it: out along the path's axis, across, back.
Polyline closed_far(const Polyline& path, double far) {
  const Vec3 u = path.front(), v = path.back();
  const Vec3 axis = (v - u).normalized();
  Vec3 side = axis.unitOrthogonal();
  Polyline closed = path;
  for (const Vec3& p : {Vec3(v + far * axis), Vec3(v + far * axis + far * side),
                        Vec3(u - far * axis + far * side), Vec3(u - far * axis)})
    closed.push_back(p);
  closed.push_back(u);
  return closed;
}

// The shortest loop that verifies among, for every surface vertex s within `radius` of `centre`,
// the cycles through s formed by one non-tree edge of the shortest-path tree from s whose two
// ends hang below different children of s; cycles not linked with the neck are skipped. Only
// loops shorter than `upper` (a length known to verify) are searched; returns `upper` when none.
double brute_force_shortest(const SurfaceMesh& mesh, const SurfaceQueries& surface,
                            const Neck& neck, const Vec3& centre, double radius, double lift,
                            double upper) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      const double len = (mesh.vertices[a] - mesh.vertices[b]).norm();
      adj[a].push_back({b, len});
      adj[b].push_back({a, len});
    }
  std::vector<Vec3> normals(n, Vec3::Zero());
  for (const auto& f : mesh.faces) {
    const Vec3 nf = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                        .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    for (int v : f) normals[v] += nf;
  }
  for (auto& nv : normals) nv.normalize();
  const Polyline feature = closed_far(neck.path, 10 * bounding_box(mesh).diagonal());
  double best = upper;
  for (int s = 0; s < n; ++s) {
    if ((mesh.vertices[s] - centre).norm() > radius) continue;
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<int> parent(n, -1), branch(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    dist[s] = 0;
    q.push({0, s});
    while (!q.empty()) {
      auto [d, v] = q.top();
      q.pop();
      if (d > dist[v] || d > 0.5 * best) continue;
      for (auto [u, len] : adj[v])
        if (d + len < dist[u]) {
          dist[u] = d + len;
          parent[u] = v;
          branch[u] = v == s ? u : branch[v];
          q.push({dist[u], u});
        }
    }
    std::vector<std::tuple<double, int, int>> cycles;
    for (int v = 0; v < n; ++v)
      for (auto [u, len] : adj[v])
        if (v < u && branch[v] >= 0 && branch[u] >= 0 && branch[v] != branch[u] && parent[u] != v &&
            parent[v] != u && dist[u] + dist[v] + len < best)
          cycles.push_back({dist[u] + dist[v] + len, v, u});
    std::sort(cycles.begin(), cycles.end());
    for (auto [len, v, u] : cycles) {
      Polyline points;
      for (int w = v; w != -1; w = parent[w])
        points.push_back(mesh.vertices[w] + lift * normals[w]);
      std::reverse(points.begin(), points.end());
      for (int w = u; w != s; w = parent[w])
        points.insert(points.begin(), mesh.vertices[w] + lift * normals[w]);
      points.push_back(points.front());
      const LinkingResult lk = linking_number(points, feature);
      if (lk.curves_intersect || lk.linking_number == 0) continue;
      if (verify_neck(surface, Loop{{points}}, neck).caged()) {
        best = std::min(best, len);
        break;
      }
    }
  }
  return best;
}

struct Case {
  SurfaceMesh mesh;
  Neck neck;
};

TEST(CagingLoops, DumbbellLoopHugsTheBarAndIsCagedByTheorem2) {
  const ProceduralObject dumbbell = make_procedural("dumbbell");
  const double r = dumbbell.sizes.at("neck_radius"), R = dumbbell.sizes.at("wide_radius");
  const NeckReport necks = find_necks(dumbbell.mesh);
  ASSERT_EQ(necks.necks.size(), 1u);
  const SurfaceGraph graph(dumbbell.mesh);
  const SurfaceQueries surface(dumbbell.mesh);
  const FeatureLoop loop = neck_caging_loop(graph, surface, necks.necks[0]);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_TRUE(loop.certificate.caged());
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2");
  EXPECT_NEAR(loop.length, 2 * M_PI * r, 0.15 * 2 * M_PI * r);
  // On the bar: the balls' centres are at z = R and z = R + 2R + L... the bar spans the gap
  // between the two balls along the z axis.
  const double bar_start = 2 * R, bar_end = 2 * R + dumbbell.params.at("L");
  for (const Vec3& p : loop.loop.tools.front()) {
    EXPECT_GT(p.z(), bar_start - 0.002);
    EXPECT_LT(p.z(), bar_end + 0.002);
    EXPECT_NEAR(std::hypot(p.x(), p.y()), r, 0.002);
  }
}

TEST(CagingLoops, LoopsCommandPrintsALoopThatVerifyReChecks) {
  const std::string dir = cagebench::testing::fresh_temp_dir("loops_cli");
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json";
  const auto r =
      cagebench::testing::run_cagebench("loops --json --out " + dir + "/loops.json " + scene, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["loops"].size(), 1u);
  EXPECT_TRUE(j["loops"][0]["found"]);
  EXPECT_EQ(j["loops"][0]["certificate"]["verdict"], "caged");
  const auto obj =
      cagebench::testing::run_cagebench("object " + scene + " --out " + dir + "/dumbbell.off");
  ASSERT_EQ(obj.exit_code, 0) << obj.err;
  const auto v =
      cagebench::testing::run_cagebench("verify --json --mesh " + dir + "/dumbbell.off --loop " +
                                        dir + "/loops.json --neck " + dir + "/loops.json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(nlohmann::json::parse(v.out)["verdict"], "caged");
  EXPECT_EQ(cagebench::testing::run_cagebench("loops " + dir + "/missing.off").exit_code, 2);
}

void expect_short_verified_loop(const SurfaceMesh& mesh, const Neck& neck,
                                const std::string& what) {
  const SurfaceGraph graph(mesh);
  const SurfaceQueries surface(mesh);
  const FeatureLoop loop = neck_caging_loop(graph, surface, neck);
  ASSERT_TRUE(loop.found) << what << ": " << loop.reason;
  EXPECT_TRUE(loop.certificate.caged()) << what;
  const double lift = 1e-4 * bounding_box(mesh).diagonal();
  const double shortest =
      brute_force_shortest(mesh, surface, neck, loop.start, 1.5 * neck.d, lift, loop.length);
  EXPECT_LE(loop.length, 1.5 * shortest) << what << ": brute force found " << shortest;
}

TEST(CagingLoops, QueenWaistLoopIsShort) {
  const SurfaceMesh mesh =
      scene_object_mesh(load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/queen.json"));
  const NeckReport necks = find_necks(mesh);
  ASSERT_FALSE(necks.necks.empty());
  expect_short_verified_loop(mesh, necks.necks[0], "queen");
}

TEST(CagingLoops, BearNeckLoopIsCertifiedByReachAndShort) {
  const SurfaceMesh mesh =
      scene_object_mesh(load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/bear.json"));
  const NeckReport necks = find_necks(mesh);
  ASSERT_FALSE(necks.necks.empty());
  // The head-torso neck: the neck whose path is highest (the bear stands on z = 0).
  const Neck* head = nullptr;
  for (const Neck& n : necks.necks) {
    double top = 0;
    for (const Vec3& p : n.path) top = std::max(top, p.z());
    if (!head || top > head->path.back().z()) head = &n;
  }
  ASSERT_NE(head, nullptr);
  const SurfaceGraph graph(mesh);
  const SurfaceQueries surface(mesh);
  const FeatureLoop loop = neck_caging_loop(graph, surface, *head);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2 (reach)");
  expect_short_verified_loop(mesh, *head, "bear");
}

}  // namespace
