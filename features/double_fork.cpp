#include "cagebench/features/double_fork.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/distance.hpp"
#include "cagebench/geometry/rooted_forest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

namespace cagebench {
namespace {

constexpr std::size_t kMaxLeaves = 200;  // the tables hold L^3 distances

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

std::vector<SkeletonFork> find_double_forks(const Skeleton& s, const ForkSearchOptions& options,
                                            ForkSearchStats* stats) {
  if (s.size.size() != s.vertices.size())
    throw InputError("double forks: the skeleton needs one size per vertex");
  const RootedForest forest(s.vertices.size(), s.edges, "double forks");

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
                                        const ForkSearchOptions& search_options,
                                        const StageListener& listener) {
  DoubleForkAnalysis out;
  {
    const StageScope stage(listener, Stage::kSkeleton);
    out.skeleton = skeletonize(mesh, skeleton_options, &out.skeleton_stats);
  }
  {
    const StageScope stage(listener, Stage::kForkSearch);
    out.skeleton_forks = find_double_forks(out.skeleton, search_options, &out.search_stats);
  }
  for (const SkeletonFork& f : out.skeleton_forks)
    out.forks.push_back(to_double_fork(out.skeleton, f));
  return out;
}

}  // namespace cagebench
