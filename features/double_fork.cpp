#include "cagebench/features/double_fork.hpp"

#include "cagebench/base/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

namespace cagebench {
namespace {

constexpr std::size_t kMaxLeaves = 200;  // the tables hold L^3 distances

// The skeleton forest rooted per component at its smallest vertex, with ancestor queries.
class RootedForest {
 public:
  explicit RootedForest(const Skeleton& s) : n_(s.vertices.size()) {
    // Adjacency in compressed rows; each entry carries the edge index.
    offset_.assign(n_ + 1, 0);
    for (const auto& e : s.edges) {
      check_vertex(e[0]);
      check_vertex(e[1]);
      ++offset_[e[0] + 1];
      ++offset_[e[1] + 1];
    }
    for (std::size_t i = 0; i < n_; ++i) offset_[i + 1] += offset_[i];
    neighbours_.resize(offset_[n_]);
    std::vector<std::size_t> fill(offset_.begin(), offset_.end() - 1);
    for (std::size_t e = 0; e < s.edges.size(); ++e) {
      const auto [a, b] = s.edges[e];
      neighbours_[fill[a]++] = {b, static_cast<int>(e)};
      neighbours_[fill[b]++] = {a, static_cast<int>(e)};
    }

    parent_.assign(n_, -1);
    parent_edge_.assign(n_, -1);
    depth_.assign(n_, -1);
    tin_.assign(n_, 0);
    tout_.assign(n_, 0);
    component_.assign(n_, -1);
    int clock = 0;
    int components = 0;
    std::vector<std::pair<int, std::size_t>> stack;  // vertex, next neighbour slot
    for (std::size_t r = 0; r < n_; ++r) {
      if (depth_[r] >= 0) continue;
      const int root = static_cast<int>(r);
      depth_[root] = 0;
      component_[root] = components;
      tin_[root] = clock++;
      stack.push_back({root, offset_[root]});
      while (!stack.empty()) {
        auto& [x, slot] = stack.back();
        if (slot == offset_[x + 1]) {
          tout_[x] = clock++;
          stack.pop_back();
          continue;
        }
        const Neighbour next = neighbours_[slot++];
        const int y = next.vertex;
        if (y == parent_[x]) continue;
        if (depth_[y] >= 0) throw InputError("double forks: the skeleton graph has a cycle");
        parent_[y] = x;
        parent_edge_[y] = next.edge;
        depth_[y] = depth_[x] + 1;
        component_[y] = component_[x];
        tin_[y] = clock++;
        stack.push_back({y, offset_[y]});
      }
      ++components;
    }
  }

  struct Neighbour {
    int vertex;
    int edge;
  };

  std::size_t size() const { return n_; }
  int degree(int x) const { return static_cast<int>(offset_[x + 1] - offset_[x]); }
  const Neighbour* begin(int x) const { return neighbours_.data() + offset_[x]; }
  const Neighbour* end(int x) const { return neighbours_.data() + offset_[x + 1]; }
  int component(int x) const { return component_[x]; }
  int parent(int x) const { return parent_[x]; }
  int parent_edge(int x) const { return parent_edge_[x]; }
  int tin(int x) const { return tin_[x]; }
  int tout(int x) const { return tout_[x]; }

  // True when a is x or an ancestor of x.
  bool is_ancestor(int a, int x) const { return tin_[a] <= tin_[x] && tout_[x] <= tout_[a]; }

  // Lowest common ancestor of a and b (same component).
  int lca(int a, int b) const {
    while (!is_ancestor(a, b)) a = parent_[a];
    return a;
  }

  // True when x lies on the tree path a -> b whose lowest common ancestor is top.
  bool on_path(int x, int a, int b, int top) const {
    return is_ancestor(top, x) && (is_ancestor(x, a) || is_ancestor(x, b));
  }

  // The tree path a -> b.
  std::vector<int> path(int a, int b) const {
    const int top = lca(a, b);
    std::vector<int> up;
    for (int x = a; x != top; x = parent_[x]) up.push_back(x);
    up.push_back(top);
    std::vector<int> down;
    for (int x = b; x != top; x = parent_[x]) down.push_back(x);
    up.insert(up.end(), down.rbegin(), down.rend());
    return up;
  }

 private:
  void check_vertex(int x) const {
    if (x < 0 || static_cast<std::size_t>(x) >= n_)
      throw InputError("double forks: a skeleton edge refers to a missing vertex");
  }

  std::size_t n_;
  std::vector<std::size_t> offset_;
  std::vector<Neighbour> neighbours_;
  std::vector<int> parent_, parent_edge_, depth_, tin_, tout_, component_;
};

// A candidate fork: leaf indices (a < b) for p, (c < e) for p', pair(a, b) < pair(c, e).
struct Candidate {
  double d;
  int a, b, c, e;
};

bool better(const Candidate& x, const Candidate& y) {
  if (x.d != y.d) return x.d > y.d;
  return std::tie(x.a, x.b, x.c, x.e) < std::tie(y.a, y.b, y.c, y.e);
}

// For leaves a, b (indices into `leaves`): dist[(a * L + b) * L + y] = distance from leaf y to
// the polyline of the tree path a -> b, and top[a * L + b] = the path's highest vertex (-1 and
// infinity when a and b lie in different trees). Each leaf walks once up to its root, carrying
// the running minimum over the edges passed; at each ancestor w the leaves newly found in w's
// subtree have w as their lowest common ancestor with the walking leaf.
struct LeafTables {
  std::vector<double> dist;
  std::vector<int> top;
};

LeafTables leaf_tables(const Skeleton& s, const RootedForest& forest,
                       const std::vector<int>& leaves) {
  const std::size_t L = leaves.size();
  const double inf = std::numeric_limits<double>::infinity();

  // Distance of every edge (segment) to every leaf.
  std::vector<double> edge_leaf(s.edges.size() * L);
  for (std::size_t e = 0; e < s.edges.size(); ++e) {
    const Vec3& p = s.vertices[s.edges[e][0]];
    const Vec3& q = s.vertices[s.edges[e][1]];
    for (std::size_t y = 0; y < L; ++y)
      edge_leaf[e * L + y] = point_segment_distance(s.vertices[leaves[y]], p, q);
  }

  // Leaves in depth-first order: a subtree's leaves are a contiguous run.
  std::vector<int> order(L);
  for (std::size_t i = 0; i < L; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return forest.tin(leaves[x]) < forest.tin(leaves[y]); });
  std::vector<int> order_tin(L);
  for (std::size_t i = 0; i < L; ++i) order_tin[i] = forest.tin(leaves[order[i]]);

  LeafTables t;
  t.dist.assign(L * L * L, inf);  // first the half-paths: dist(path(a, top), y)
  t.top.assign(L * L, -1);
  std::vector<double> running(L);
  for (std::size_t ia = 0; ia < L; ++ia) {
    const int a = leaves[ia];
    for (std::size_t y = 0; y < L; ++y) running[y] = (s.vertices[a] - s.vertices[leaves[y]]).norm();
    const auto self = std::lower_bound(order_tin.begin(), order_tin.end(), forest.tin(a));
    std::size_t lo = static_cast<std::size_t>(self - order_tin.begin()), hi = lo + 1;
    for (int w = a;;) {
      const std::size_t new_lo = static_cast<std::size_t>(
          std::lower_bound(order_tin.begin(), order_tin.end(), forest.tin(w)) - order_tin.begin());
      const std::size_t new_hi = static_cast<std::size_t>(
          std::upper_bound(order_tin.begin(), order_tin.end(), forest.tout(w)) - order_tin.begin());
      auto record = [&](std::size_t k) {
        const std::size_t ib = static_cast<std::size_t>(order[k]);
        std::copy(running.begin(), running.end(), t.dist.begin() + (ia * L + ib) * L);
        t.top[ia * L + ib] = w;
      };
      for (std::size_t k = new_lo; k < lo; ++k) record(k);
      for (std::size_t k = hi; k < new_hi; ++k) record(k);
      lo = new_lo;
      hi = new_hi;
      const int up = forest.parent(w);
      if (up < 0) break;
      const double* e = &edge_leaf[static_cast<std::size_t>(forest.parent_edge(w)) * L];
      for (std::size_t y = 0; y < L; ++y) running[y] = std::min(running[y], e[y]);
      w = up;
    }
  }
  // Whole paths: path(a, b) = path(a, top) + path(top, b).
  for (std::size_t a = 0; a < L; ++a)
    for (std::size_t b = a + 1; b < L; ++b) {
      if (t.top[a * L + b] < 0) continue;
      double* ab = &t.dist[(a * L + b) * L];
      double* ba = &t.dist[(b * L + a) * L];
      for (std::size_t y = 0; y < L; ++y) ab[y] = ba[y] = std::min(ab[y], ba[y]);
    }
  return t;
}

}  // namespace

double point_segment_distance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (x - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - x).norm();
}

double point_polyline_distance(const Vec3& x, const Polyline& line) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  if (line.size() == 1) return (line.front() - x).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    best = std::min(best, point_segment_distance(x, line[i], line[i + 1]));
  return best;
}

std::vector<SkeletonFork> find_double_forks(const Skeleton& s, const ForkSearchOptions& options,
                                            ForkSearchStats* stats) {
  if (s.size.size() != s.vertices.size())
    throw InputError("double forks: the skeleton needs one size per vertex");
  const RootedForest forest(s);

  std::vector<int> leaves;
  for (std::size_t x = 0; x < forest.size(); ++x)
    if (forest.degree(static_cast<int>(x)) == 1) leaves.push_back(static_cast<int>(x));
  const std::size_t L = leaves.size();
  if (L > kMaxLeaves)
    throw InputError("double forks: the skeleton has " + std::to_string(L) +
                     " leaves, more than the " + std::to_string(kMaxLeaves) +
                     " supported; skeletonize with a coarser minimum edge length");

  ForkSearchStats local;
  local.leaves = L;
  std::vector<Candidate> kept;
  if (L >= 4) {
    const LeafTables tables = leaf_tables(s, forest, leaves);
    const std::vector<double>& dist = tables.dist;
    const std::vector<int>& top = tables.top;
    auto D = [&](std::size_t a, std::size_t b, std::size_t y) { return dist[(a * L + b) * L + y]; };

    const bool best_only = options.min_d < 0;
    double threshold = best_only ? 0.0 : options.min_d;
    const std::size_t cap = best_only ? 1 : std::max<std::size_t>(options.max_forks, 1);
    std::vector<std::size_t> far;  // leaves farther than the threshold from p
    for (std::size_t a = 0; a < L; ++a) {
      for (std::size_t b = a + 1; b < L; ++b) {
        const int ab_top = top[a * L + b];
        if (ab_top < 0) continue;
        far.clear();
        for (std::size_t y = a + 1; y < L; ++y)
          if (D(a, b, y) > threshold) far.push_back(y);
        // p' = path(c, e), c < e, both far from p, and pair(c, e) after pair(a, b).
        for (std::size_t i = 0; i < far.size(); ++i) {
          const std::size_t c = far[i];
          const double pc = D(a, b, c);
          if (pc <= threshold) continue;
          for (std::size_t k = i + 1; k < far.size(); ++k) {
            const std::size_t e = far[k];
            const int ce_top = top[c * L + e];
            if (ce_top < 0) continue;
            const double d = std::min({pc, D(a, b, e), D(c, e, a), D(c, e, b)});
            ++local.evaluated;
            if (!(d > threshold)) continue;
            const int ua = leaves[a], ub = leaves[b], uc = leaves[c], ue = leaves[e];
            const bool meet =
                forest.on_path(ce_top, ua, ub, ab_top) || forest.on_path(ab_top, uc, ue, ce_top);
            if (!meet) continue;
            const Candidate found{d, static_cast<int>(a), static_cast<int>(b), static_cast<int>(c),
                                  static_cast<int>(e)};
            if (best_only) {
              kept.assign(1, found);
              threshold = d;
              if (!(pc > threshold)) break;
              continue;
            }
            ++local.qualifying;
            kept.push_back(found);
            if (kept.size() >= 4 * cap) {
              std::nth_element(kept.begin(), kept.begin() + static_cast<long>(cap), kept.end(),
                               better);
              kept.resize(cap);
            }
          }
        }
      }
    }
    std::sort(kept.begin(), kept.end(), better);
    if (kept.size() > cap) kept.resize(cap);
  }
  if (stats) *stats = local;

  std::vector<SkeletonFork> forks;
  for (const Candidate& c : kept) {
    SkeletonFork f;
    f.u = leaves[c.a];
    f.v = leaves[c.b];
    f.u_prime = leaves[c.c];
    f.v_prime = leaves[c.e];
    f.p = forest.path(f.u, f.v);
    f.p_prime = forest.path(f.u_prime, f.v_prime);
    f.d = c.d;
    const int other_top = forest.lca(f.u_prime, f.v_prime);
    for (int x : f.p)
      if (forest.on_path(x, f.u_prime, f.v_prime, other_top)) f.central.push_back(x);
    f.epsilon = std::numeric_limits<double>::infinity();
    for (int x : f.p) f.epsilon = std::min(f.epsilon, s.size[x]);
    for (int x : f.p_prime) f.epsilon = std::min(f.epsilon, s.size[x]);
    forks.push_back(std::move(f));
  }
  return forks;
}

DoubleFork to_double_fork(const Skeleton& s, const SkeletonFork& f) {
  DoubleFork out;
  for (int x : f.p) out.p.push_back(s.vertices[x]);
  for (int x : f.p_prime) out.p_prime.push_back(s.vertices[x]);
  for (int x : f.central) out.central.push_back(s.vertices[x]);
  out.d = f.d;
  out.epsilon = f.epsilon;
  return out;
}

DoubleForkAnalysis analyze_double_forks(const SurfaceMesh& mesh,
                                        const SkeletonOptions& skeleton_options,
                                        const ForkSearchOptions& search_options) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  DoubleForkAnalysis out;
  const auto t0 = Clock::now();
  out.skeleton = skeletonize(mesh, skeleton_options, &out.skeleton_stats);
  const auto t1 = Clock::now();
  out.skeleton_forks = find_double_forks(out.skeleton, search_options, &out.search_stats);
  const auto t2 = Clock::now();
  for (const SkeletonFork& f : out.skeleton_forks)
    out.forks.push_back(to_double_fork(out.skeleton, f));
  out.skeleton_ms = ms(t0, t1);
  out.search_ms = ms(t1, t2);
  return out;
}

}  // namespace cagebench
