// Curve skeletons and double forks (Definitions 12, 13; section VI-B). Every fork the search
// reports is checked against Definition 12 by an independent brute-force checker, and the
// largest d is compared with a brute-force enumeration of all leaf quadruples.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/skeleton.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <string>
#include <vector>

namespace cagebench {
namespace {

// ---------------------------------------------------------------------------------------------
// Skeletons, one per object for the whole test binary.

SurfaceMesh object_mesh(const std::string& name) {
  if (name.ends_with(".off")) return read_mesh(packaged_mesh(name));
  return make_procedural(name).mesh;
}

const Skeleton& skeleton_of(const std::string& name, SkeletonStats* stats = nullptr) {
  static std::map<std::string, std::pair<Skeleton, SkeletonStats>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    SkeletonStats s;
    Skeleton sk = skeletonize(object_mesh(name), {}, &s);
    it = cache.emplace(name, std::make_pair(std::move(sk), s)).first;
  }
  if (stats) *stats = it->second.second;
  return it->second.first;
}

// ---------------------------------------------------------------------------------------------
// Independent brute force: graph paths by breadth-first search, distances by sampling-free
// closed form written apart from the library's.

double segment_distance(const Vec3& x, const Vec3& a, const Vec3& b) {
  // Minimise |a + t (b - a) - x|^2 over t in [0, 1]: the minimum is at t* clamped, or an end.
  const Vec3 d = b - a;
  const double dd = d.dot(d);
  double best = std::min((x - a).norm(), (x - b).norm());
  if (dd > 0) {
    const double t = (x - a).dot(d) / dd;
    if (t > 0 && t < 1) best = std::min(best, (a + t * d - x).norm());
  }
  return best;
}

double polyline_distance(const Vec3& x, const std::vector<Vec3>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& q : line) best = std::min(best, (q - x).norm());
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    best = std::min(best, segment_distance(x, line[i], line[i + 1]));
  return best;
}

class BruteForce {
 public:
  explicit BruteForce(const Skeleton& s) : s_(s), adjacent_(s.vertices.size()) {
    for (const auto& e : s.edges) {
      adjacent_[e[0]].insert(e[1]);
      adjacent_[e[1]].insert(e[0]);
    }
    for (std::size_t i = 0; i < s.vertices.size(); ++i) {
      index_[key(s.vertices[i])] = static_cast<int>(i);
      if (adjacent_[i].size() == 1) leaves_.push_back(static_cast<int>(i));
    }
  }

  const std::vector<int>& leaves() const { return leaves_; }

  // Vertex path a -> b by breadth-first search; empty when b is unreachable.
  std::vector<int> path(int a, int b) const {
    std::vector<int> from(s_.vertices.size(), -2);
    std::queue<int> q;
    q.push(a);
    from[a] = -1;
    while (!q.empty()) {
      const int x = q.front();
      q.pop();
      if (x == b) break;
      for (int y : adjacent_[x])
        if (from[y] == -2) {
          from[y] = x;
          q.push(y);
        }
    }
    if (from[b] == -2) return {};
    std::vector<int> out;
    for (int x = b; x != -1; x = from[x]) out.push_back(x);
    std::reverse(out.begin(), out.end());
    return out;
  }

  std::vector<Vec3> points(const std::vector<int>& path) const {
    std::vector<Vec3> out;
    for (int x : path) out.push_back(s_.vertices[x]);
    return out;
  }

  // The value of Definition 12 for two vertex paths; -1 when they share no vertex.
  double value(const std::vector<int>& p, const std::vector<int>& q) const {
    const std::set<int> ps(p.begin(), p.end());
    bool meet = false;
    for (int x : q) meet = meet || ps.count(x);
    if (!meet) return -1;
    const auto P = points(p), Q = points(q);
    return std::min({polyline_distance(Q.front(), P), polyline_distance(Q.back(), P),
                     polyline_distance(P.front(), Q), polyline_distance(P.back(), Q)});
  }

  // Checks a reported fork against Definition 12 and the skeleton: p and p' are simple paths
  // along skeleton edges, they share a vertex, `central` is exactly their shared vertices, every
  // segment of each path is farther than `above` from the other path's ends, and d and epsilon
  // are what they claim.
  void check(const DoubleFork& f, double above) const {
    const std::vector<int> p = indices(f.p), q = indices(f.p_prime);
    ASSERT_GE(p.size(), 2u);
    ASSERT_GE(q.size(), 2u);
    for (const auto* path : {&p, &q}) {
      EXPECT_EQ(std::set<int>(path->begin(), path->end()).size(), path->size()) << "not simple";
      for (std::size_t i = 0; i + 1 < path->size(); ++i)
        EXPECT_TRUE(adjacent_[(*path)[i]].count((*path)[i + 1])) << "not along skeleton edges";
    }
    std::set<int> shared;
    for (int x : q)
      if (std::find(p.begin(), p.end(), x) != p.end()) shared.insert(x);
    EXPECT_FALSE(shared.empty()) << "p and p' do not meet";
    const std::vector<int> central = indices(f.central);
    EXPECT_EQ(std::set<int>(central.begin(), central.end()), shared);

    const Vec3 &u = f.p.front(), &v = f.p.back(), &u2 = f.p_prime.front(), &v2 = f.p_prime.back();
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < f.p.size(); ++i)
      for (const Vec3* end : {&u2, &v2})
        smallest = std::min(smallest, segment_distance(*end, f.p[i], f.p[i + 1]));
    for (std::size_t i = 0; i + 1 < f.p_prime.size(); ++i)
      for (const Vec3* end : {&u, &v})
        smallest = std::min(smallest, segment_distance(*end, f.p_prime[i], f.p_prime[i + 1]));
    EXPECT_GT(smallest, above) << "Definition 12 fails for the requested diameter";
    EXPECT_NEAR(f.d, smallest, 1e-12 * (1 + smallest));

    double eps = std::numeric_limits<double>::infinity();
    for (int x : p) eps = std::min(eps, s_.size[x]);
    for (int x : q) eps = std::min(eps, s_.size[x]);
    EXPECT_DOUBLE_EQ(f.epsilon, eps);
  }

  // Every leaf quadruple: the largest value and how many unordered forks exceed `above`.
  std::pair<double, std::size_t> enumerate(double above) const {
    const std::size_t L = leaves_.size();
    std::map<std::pair<int, int>, std::vector<int>> paths;
    for (std::size_t i = 0; i < L; ++i)
      for (std::size_t j = i + 1; j < L; ++j) {
        auto pth = path(leaves_[i], leaves_[j]);
        if (!pth.empty()) paths[{static_cast<int>(i), static_cast<int>(j)}] = pth;
      }
    double best = 0;
    std::size_t count = 0;
    for (auto a = paths.begin(); a != paths.end(); ++a)
      for (auto b = std::next(a); b != paths.end(); ++b) {
        const double d = value(a->second, b->second);
        if (d <= 0) continue;
        best = std::max(best, d);
        if (d > above) ++count;
      }
    return {best, count};
  }

 private:
  static std::array<double, 3> key(const Vec3& p) { return {p.x(), p.y(), p.z()}; }
  std::vector<int> indices(const std::vector<Vec3>& points) const {
    std::vector<int> out;
    for (const Vec3& x : points) {
      auto it = index_.find(key(x));
      EXPECT_NE(it, index_.end()) << "point is not a skeleton vertex";
      out.push_back(it == index_.end() ? -1 : it->second);
    }
    return out;
  }

  const Skeleton& s_;
  std::vector<std::set<int>> adjacent_;
  std::map<std::array<double, 3>, int> index_;
  std::vector<int> leaves_;
};

// ---------------------------------------------------------------------------------------------
// Hand-made skeletons with exact answers.

Skeleton star(const std::vector<Vec3>& arm_ends, int points_per_arm) {
  Skeleton s;
  s.vertices.push_back(Vec3::Zero());
  for (const Vec3& end : arm_ends) {
    int previous = 0;
    for (int k = 1; k <= points_per_arm; ++k) {
      s.vertices.push_back(end * (double(k) / points_per_arm));
      const int current = static_cast<int>(s.vertices.size()) - 1;
      s.edges.push_back({previous, current});
      previous = current;
    }
  }
  s.size.assign(s.vertices.size(), 0.1);
  std::sort(s.edges.begin(), s.edges.end());
  return s;
}

TEST(DoubleForkSearch, CrossOfFourUnitArmsHasDiameterOne) {
  // p runs along the x axis, p' along the y axis; each end is exactly 1 from the other path.
  const Skeleton s = star({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, 5);
  const auto best = find_double_forks(s);
  ASSERT_EQ(best.size(), 1u);
  EXPECT_NEAR(best[0].d, 1.0, 1e-15);
  EXPECT_EQ(best[0].central, std::vector<int>{0});
  EXPECT_DOUBLE_EQ(best[0].epsilon, 0.1);
  // Definition 12 is strict: no fork of diameter 1, one of diameter just below.
  EXPECT_TRUE(find_double_forks(s, {.min_d = 1.0}).empty());
  ForkSearchStats stats;
  // All three pairings of the ends meet at the centre with d = 1 (an L-shaped p is a fork too).
  EXPECT_EQ(find_double_forks(s, {.min_d = 0.999}, &stats).size(), 3u);
  EXPECT_EQ(stats.qualifying, 3u);
  EXPECT_EQ(stats.leaves, 4u);
}

TEST(DoubleForkSearch, DistancesAreToSegmentsNotOnlyVertices) {
  // Four one-segment arms from the origin: u = (-2, 1), v = (2, 1), u' = (0, 1), v' = (0, -3).
  // The end (0, 1) is 2 / sqrt(5) from the segment to (2, 1) (its nearest point lies inside the
  // segment) but 1 from that segment's vertices. All three pairings of the ends give 2 / sqrt(5).
  Skeleton s;
  s.vertices = {{0, 0, 0}, {-2, 1, 0}, {2, 1, 0}, {0, 1, 0}, {0, -3, 0}};
  s.edges = {{0, 1}, {0, 2}, {0, 3}, {0, 4}};
  s.size.assign(s.vertices.size(), 0.05);
  const auto best = find_double_forks(s);
  ASSERT_EQ(best.size(), 1u);
  EXPECT_NEAR(best[0].d, 2 / std::sqrt(5.0), 1e-15);
  ForkSearchStats stats;
  EXPECT_EQ(find_double_forks(s, {.min_d = 0.5}, &stats).size(), 3u);
  EXPECT_EQ(stats.qualifying, 3u);
  EXPECT_TRUE(find_double_forks(s, {.min_d = 0.9}).empty());
  const BruteForce brute(s);
  EXPECT_NEAR(best[0].d, brute.enumerate(0).first, 1e-15);
  brute.check(to_double_fork(s, best[0]), 0.5);
}

TEST(DoubleForkSearch, PathOrDisconnectedSkeletonHasNoFork) {
  Skeleton line;
  for (int i = 0; i < 10; ++i) line.vertices.push_back(Vec3(i, 0.1 * i * i, 0));
  for (int i = 0; i + 1 < 10; ++i) line.edges.push_back({i, i + 1});
  line.size.assign(10, 1);
  EXPECT_TRUE(find_double_forks(line).empty());
  EXPECT_TRUE(find_double_forks(line, {.min_d = 0}).empty());
  // Two crosses far apart: each has its own fork, none mixes the components.
  Skeleton two = star({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, 2);
  const std::size_t offset = two.vertices.size();
  const Skeleton other = star({{2, 0, 0}, {-2, 0, 0}, {0, 2, 0}, {0, -2, 0}}, 2);
  for (const Vec3& x : other.vertices) two.vertices.push_back(x + Vec3(100, 0, 0));
  for (const auto& e : other.edges) two.edges.push_back({e[0] + int(offset), e[1] + int(offset)});
  two.size.assign(two.vertices.size(), 0.1);
  const auto best = find_double_forks(two);
  ASSERT_EQ(best.size(), 1u);
  EXPECT_NEAR(best[0].d, 2.0, 1e-12);
  ForkSearchStats stats;
  find_double_forks(two, {.min_d = 0}, &stats);
  EXPECT_EQ(stats.qualifying, 6u);  // three pairings in each cross
}

TEST(Skeleton, MaximumSpanningForestKeepsTheWidestEdges) {
  // A square with a diagonal plus a separate edge: the two lightest square edges close cycles.
  const std::vector<std::array<int, 2>> edges = {{0, 1}, {1, 2}, {2, 3}, {3, 0},
                                                 {0, 2}, {4, 5}, {5, 4}, {6, 6}};
  const std::vector<double> weight = {5, 1, 4, 2, 3, 7, 7, 9};
  const auto kept = maximum_spanning_forest(7, edges, weight);
  const std::vector<std::array<int, 2>> expected = {{0, 1}, {0, 2}, {2, 3}, {4, 5}};
  EXPECT_EQ(kept, expected);
}

// ---------------------------------------------------------------------------------------------
// Skeletons of objects.

TEST(Skeleton, TorusLosesExactlyOneEdgeToItsCycleAndHasNoFork) {
  SkeletonStats stats;
  const Skeleton& s = skeleton_of("torus", &stats);
  EXPECT_EQ(stats.components, 1u);
  EXPECT_EQ(stats.removed_edges, 1u);  // the skeleton of a genus-1 surface has one cycle
  EXPECT_EQ(s.edges.size() + 1, s.vertices.size());
  EXPECT_TRUE(find_double_forks(s).empty());  // a circle cut open is a path
  const double major = procedural_defaults("torus").at("major_radius");
  const double minor = procedural_defaults("torus").at("minor_radius");
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const Vec3& x = s.vertices[i];
    EXPECT_NEAR(std::hypot(x.x(), x.y()), major, 0.25 * minor);
    EXPECT_NEAR(s.size[i], minor, 0.25 * minor);  // the core circle is minor_radius deep
  }
}

TEST(Skeleton, IsDeterministicWhateverTheHeapLayout) {
  const SurfaceMesh mesh = object_mesh("dumbbell");
  const Skeleton a = skeletonize(mesh);
  std::vector<std::unique_ptr<double[]>> noise;  // shift later allocations
  for (int i = 0; i < 257; ++i) noise.emplace_back(new double[17 + i]);
  const Skeleton b = skeletonize(mesh);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.size, b.size);
}

TEST(Skeleton, RefusesAnOpenSurface) {
  SurfaceMesh open = object_mesh("dumbbell");
  open.faces.pop_back();
  EXPECT_THROW(skeletonize(open), InputError);
}

TEST(DoubleForks, TableForkRunsFootToFootThroughTheTop) {
  const ProceduralObject table = make_procedural("table");
  const double sx = table.sizes.at("leg_spacing_x"), sy = table.sizes.at("leg_spacing_y");
  const double h = table.sizes.at("height"), t = table.sizes.at("top_thickness");
  const double leg = table.sizes.at("leg_width"), leg_length = table.sizes.at("leg_length");
  // Analytic diameter of the foot-to-foot fork on the table's medial curves: p runs up one leg
  // axis, through the top and down the diagonally opposite leg; p' likewise through the other
  // two legs. A foot of p' is leg_spacing_x or leg_spacing_y away from the legs of p and at
  // least height - top_thickness below the top, so d = min(sx, sy, h - t).
  const double analytic = std::min({sx, sy, h - t});
  const Skeleton& s = skeleton_of("table");
  const auto forks = find_double_forks(s);
  ASSERT_EQ(forks.size(), 1u);
  const DoubleFork f = to_double_fork(s, forks[0]);
  EXPECT_GE(f.d, 0.8 * analytic);
  EXPECT_LE(f.d, analytic * 1.02);

  // The four ends are the four feet, one per leg.
  std::set<std::pair<int, int>> legs;
  for (const Vec3& end : {f.p.front(), f.p.back(), f.p_prime.front(), f.p_prime.back()}) {
    EXPECT_LT(end.z(), leg_length / 4);
    const int ix = end.x() > 0 ? 1 : -1, iy = end.y() > 0 ? 1 : -1;
    EXPECT_NEAR(end.x(), ix * sx / 2, leg / 2);
    EXPECT_NEAR(end.y(), iy * sy / 2, leg / 2);
    legs.insert({ix, iy});
  }
  EXPECT_EQ(legs.size(), 4u);
  // Both paths pass through the top, and meet there.
  for (const Polyline* path : {&f.p, &f.p_prime}) {
    double top = 0;
    for (const Vec3& x : *path) top = std::max(top, x.z());
    EXPECT_GT(top, h - t);
  }
  for (const Vec3& c : f.central) EXPECT_GT(c.z(), h - t - leg);
  BruteForce(s).check(f, 0);
}

TEST(DoubleForks, MonitorHasAForkCentredOnTheColumn) {
  const ProceduralObject monitor = make_procedural("monitor");
  const double rc = monitor.sizes.at("column_radius"), cx = monitor.sizes.at("column_x"),
               cy = monitor.sizes.at("column_y");
  const double bottom = monitor.sizes.at("base_thickness"), top = monitor.sizes.at("screen_bottom");
  const double bw = monitor.sizes.at("base_width"), bd = monitor.sizes.at("base_depth");
  const Skeleton& s = skeleton_of("monitor");
  auto in_column = [&](const Vec3& x) {
    return std::hypot(x.x() - cx, x.y() - cy) <= rc && x.z() > bottom && x.z() < top;
  };
  std::set<int> column;
  for (std::size_t i = 0; i < s.vertices.size(); ++i)
    if (in_column(s.vertices[i])) column.insert(static_cast<int>(i));
  ASSERT_GE(column.size(), 5u);

  // Among all forks, one whose shared part is the column: it holds every skeleton vertex inside
  // the column and runs from the base (z <= base_thickness) into the screen (z >= screen_bottom);
  // p and p' then go from the screen down the column to the base.
  const auto all = find_double_forks(s, {.min_d = 0, .max_forks = 100000});
  const SkeletonFork* through_column = nullptr;
  for (const auto& f : all) {
    const std::set<int> central(f.central.begin(), f.central.end());
    double low = top, high = bottom;
    for (int c : f.central) {
      low = std::min(low, s.vertices[c].z());
      high = std::max(high, s.vertices[c].z());
    }
    const bool holds_column =
        std::includes(central.begin(), central.end(), column.begin(), column.end());
    if (holds_column && low <= bottom && high >= top &&
        (!through_column || f.d > through_column->d))
      through_column = &f;
  }
  ASSERT_NE(through_column, nullptr);
  // An end of p' in a corner of the base is about the base's half-diagonal away from p, which
  // reaches the base's centre; the skeleton's branches stop short of the corners, so half of it
  // is the bound asserted.
  EXPECT_GE(through_column->d, 0.5 * std::hypot(bw / 2, bd / 2));
  BruteForce(s).check(to_double_fork(s, *through_column), 0);
}

class EveryObject : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryObject, ReportedForksSatisfyDefinition12AndTheLargestIsFound) {
  const Skeleton& s = skeleton_of(GetParam());
  const BruteForce brute(s);
  const auto best = find_double_forks(s);
  ASSERT_EQ(best.size(), 1u);
  const auto [brute_best, unused] = brute.enumerate(0);
  EXPECT_NEAR(best[0].d, brute_best, 1e-12 * brute_best);
  brute.check(to_double_fork(s, best[0]), 0);

  // All forks of diameter half the best: counted exactly, the reported ones valid and sorted.
  const double min_d = 0.5 * best[0].d;
  ForkSearchStats stats;
  const auto some = find_double_forks(s, {.min_d = min_d, .max_forks = 25}, &stats);
  EXPECT_EQ(stats.qualifying, brute.enumerate(min_d).second);
  EXPECT_EQ(some.size(), std::min<std::size_t>(25, stats.qualifying));
  ASSERT_FALSE(some.empty());
  EXPECT_EQ(some[0].d, best[0].d);
  for (std::size_t i = 0; i < some.size(); ++i) {
    brute.check(to_double_fork(s, some[i]), min_d);
    if (i > 0) {
      EXPECT_LE(some[i].d, some[i - 1].d);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, EveryObject,
                         ::testing::Values("table", "monitor", "cow.off", "elephant.off"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

// ---------------------------------------------------------------------------------------------
// The command.

int run(const std::string& args, std::string* out = nullptr) {
  const std::string command = std::string(CAGEBENCH_BINARY) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::string text;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = pclose(pipe);
  if (out) *out = text;
  return WEXITSTATUS(status);
}

TEST(ForksCommand, JsonReportReadsBackAsForks) {
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_forks";
  std::filesystem::create_directories(dir);
  const std::string mesh = (dir / "elephant.off").string();
  write_mesh(mesh, object_mesh("elephant.off"));
  std::string text;
  const std::string saved = (dir / "forks.json").string();
  ASSERT_EQ(run("forks " + mesh + " --d 0.1 --max-forks 3 --json --out " + saved, &text), 0);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(read_json_file(saved), j);
  const Skeleton& s = skeleton_of("elephant.off");
  EXPECT_EQ(j["skeleton"]["vertex_count"].get<std::size_t>(), s.vertices.size());
  EXPECT_EQ(j["skeleton"]["edge_count"].get<std::size_t>(), s.edges.size());
  EXPECT_EQ(j["skeleton"]["edges"].size(), s.edges.size());
  EXPECT_EQ(j["forks"].size(), 3u);
  EXPECT_TRUE(j["timing_ms"].contains("skeleton"));
  EXPECT_TRUE(j["timing_ms"].contains("search"));
  const BruteForce brute(s);
  for (std::size_t i = 0; i < j["forks"].size(); ++i) {
    const DoubleFork f = fork_from_json(j, "report", i);
    EXPECT_GT(f.d, 0.1);
    EXPECT_EQ(j["forks"][i]["u"], to_json(f.p.front()));
    EXPECT_EQ(j["forks"][i]["v_prime"], to_json(f.p_prime.back()));
    brute.check(f, 0.1);
  }
  EXPECT_EQ(run("forks " + (dir / "missing.off").string()), 2);
  EXPECT_EQ(run("forks " + mesh + " --d -1"), 2);
  EXPECT_EQ(run("forks --help"), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cagebench
