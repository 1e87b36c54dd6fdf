#include "cagebench/features/handles.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/union_find.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>
#include <utility>

namespace cagebench {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The edges of a closed manifold triangle surface, each with its two faces, and the vertices'
// neighbours in compressed rows.
struct EdgeGraph {
  std::vector<std::array<int, 2>> ends;   // vertex pair, smaller index first
  std::vector<std::array<int, 2>> faces;  // the two faces sharing the edge
  std::vector<double> length;
  std::vector<int> first;                      // neighbours of v: slots first[v] .. first[v+1]
  std::vector<std::pair<int, int>> neighbour;  // (vertex, edge)
};

EdgeGraph edge_graph(const SurfaceMesh& surface) {
  const int n = static_cast<int>(surface.vertices.size());
  struct Side {
    std::uint64_t key;
    int face;
  };
  std::vector<Side> sides;
  sides.reserve(3 * surface.faces.size());
  for (std::size_t f = 0; f < surface.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = surface.faces[f][k], b = surface.faces[f][(k + 1) % 3];
      if (a < 0 || b < 0 || a >= n || b >= n)
        throw InputError("handles: a face index is out of range");
      if (a > b) std::swap(a, b);
      sides.push_back({(std::uint64_t(a) << 32) | std::uint64_t(b), static_cast<int>(f)});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  EdgeGraph g;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i != 2)
      throw InputError(j - i == 1 ? "handles: the surface has a boundary edge (not closed)"
                                  : "handles: the surface has a non-manifold edge");
    const int a = static_cast<int>(sides[i].key >> 32), b = static_cast<int>(sides[i].key);
    g.ends.push_back({a, b});
    g.faces.push_back({sides[i].face, sides[i + 1].face});
    g.length.push_back((surface.vertices[a] - surface.vertices[b]).norm());
    i = j;
  }
  g.first.assign(n + 1, 0);
  for (const auto& e : g.ends) {
    ++g.first[e[0] + 1];
    ++g.first[e[1] + 1];
  }
  for (int v = 0; v < n; ++v) g.first[v + 1] += g.first[v];
  g.neighbour.resize(g.first[n]);
  std::vector<int> fill(g.first.begin(), g.first.end() - 1);
  for (std::size_t e = 0; e < g.ends.size(); ++e) {
    const auto [a, b] = g.ends[e];
    g.neighbour[fill[a]++] = {b, static_cast<int>(e)};
    g.neighbour[fill[b]++] = {a, static_cast<int>(e)};
  }
  return g;
}

// A shortest-path tree from one base vertex (Dijkstra on edge lengths).
struct PathTree {
  std::vector<double> distance;  // kInfinity: not reached (another component)
  std::vector<int> parent_edge;  // -1 at the root and where not reached
};

PathTree shortest_path_tree(const EdgeGraph& g, int root) {
  const std::size_t n = g.first.size() - 1;
  PathTree t{std::vector<double>(n, kInfinity), std::vector<int>(n, -1)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  t.distance[root] = 0;
  queue.push({0, root});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > t.distance[v]) continue;
    for (int s = g.first[v]; s < g.first[v + 1]; ++s) {
      const auto [w, e] = g.neighbour[s];
      const double dw = d + g.length[e];
      if (dw < t.distance[w]) {
        t.distance[w] = dw;
        t.parent_edge[w] = e;
        queue.push({dw, w});
      }
    }
  }
  return t;
}

int other_end(const EdgeGraph& g, int e, int v) {
  return g.ends[e][0] == v ? g.ends[e][1] : g.ends[e][0];
}

// The tree-cotree split from one base: the cotree is a spanning tree of the dual graph over the
// edges not in the path tree, taken greedily by largest loop length; the leftover edges (2g of
// the base's component) close the greedy system of loops.
struct TreeCotree {
  PathTree tree;
  std::vector<char> in_cotree;  // per edge
  std::vector<int> leftover;    // edges in neither tree, by decreasing loop length
};

TreeCotree tree_cotree(const EdgeGraph& g, int root, std::size_t face_count) {
  TreeCotree split;
  split.tree = shortest_path_tree(g, root);
  const PathTree& t = split.tree;
  std::vector<char> in_tree(g.ends.size(), 0);
  for (int e : t.parent_edge)
    if (e >= 0) in_tree[e] = 1;
  std::vector<std::pair<double, int>> candidates;
  for (std::size_t e = 0; e < g.ends.size(); ++e) {
    const auto [a, b] = g.ends[e];
    if (in_tree[e] || t.distance[a] == kInfinity) continue;
    candidates.push_back({t.distance[a] + t.distance[b] + g.length[e], static_cast<int>(e)});
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : x.second < y.second;
  });
  split.in_cotree.assign(g.ends.size(), 0);
  UnionFind faces(face_count);
  for (const auto& [weight, e] : candidates) {
    const std::size_t fa = faces.find(g.faces[e][0]), fb = faces.find(g.faces[e][1]);
    if (fa != fb) {
      faces.unite_roots(fa, fb);
      split.in_cotree[e] = 1;
    } else {
      split.leftover.push_back(e);
    }
  }
  return split;
}

// Z2 homology classes as bit rows.
using Bits = std::vector<std::uint64_t>;

void flip(Bits& bits, std::size_t k) {
  bits[k / 64] ^= std::uint64_t(1) << (k % 64);
}

bool is_zero(const Bits& bits) {
  return std::all_of(bits.begin(), bits.end(), [](std::uint64_t w) { return w == 0; });
}

// A candidate loop of a greedy system.
struct Candidate {
  double length = 0;
  std::vector<int> vertices;
  Bits bits;
};

// The cycle a leftover edge closes in the path tree, trimmed to where its two tree paths meet.
Candidate tree_loop(const EdgeGraph& g, const PathTree& t, int edge, std::vector<int>& stamp,
                    int mark, const std::vector<Bits>& edge_bits, std::size_t words) {
  Candidate c;
  c.bits.assign(words, 0);
  const auto xor_edge = [&](int e) {
    for (std::size_t w = 0; w < words; ++w) c.bits[w] ^= edge_bits[e][w];
  };
  const int a = g.ends[edge][0], b = g.ends[edge][1];
  for (int v = a;; v = other_end(g, t.parent_edge[v], v)) {
    stamp[v] = mark;
    if (t.parent_edge[v] < 0) break;
  }
  int lca = b;
  std::vector<int> from_b;
  while (stamp[lca] != mark) {
    from_b.push_back(lca);
    xor_edge(t.parent_edge[lca]);
    lca = other_end(g, t.parent_edge[lca], lca);
  }
  std::vector<int> from_a;
  for (int v = a; v != lca; v = other_end(g, t.parent_edge[v], v)) {
    from_a.push_back(v);
    xor_edge(t.parent_edge[v]);
  }
  xor_edge(edge);
  c.vertices.push_back(lca);
  c.vertices.insert(c.vertices.end(), from_a.rbegin(), from_a.rend());
  c.vertices.insert(c.vertices.end(), from_b.begin(), from_b.end());
  c.length = t.distance[a] + t.distance[b] - 2 * t.distance[lca] + g.length[edge];
  return c;
}

// Per edge, its Z2 intersection numbers with the dual cycles of a reference split (one per
// leftover edge l: l's dual edge and the cotree path between l's faces). The dual cycles are a
// homology basis and the intersection form is non-degenerate, so these numbers summed over a
// cycle's edges are its class. `offset` is the first bit of this component's cycles.
void add_dual_cycles(const EdgeGraph& g, const TreeCotree& split, std::size_t face_count,
                     std::size_t offset, std::vector<Bits>& edge_bits) {
  // The cotree rooted at the first face of the first leftover edge (its component's faces).
  std::vector<std::vector<std::pair<int, int>>> dual(face_count);
  for (std::size_t e = 0; e < g.ends.size(); ++e)
    if (split.in_cotree[e]) {
      dual[g.faces[e][0]].push_back({g.faces[e][1], static_cast<int>(e)});
      dual[g.faces[e][1]].push_back({g.faces[e][0], static_cast<int>(e)});
    }
  std::vector<int> parent_edge(face_count, -1), depth(face_count, -1), parent(face_count, -1);
  const int root = g.faces[split.leftover.front()][0];
  std::vector<int> order{root};
  depth[root] = 0;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const auto& [f, e] : dual[order[i]])
      if (depth[f] < 0) {
        depth[f] = depth[order[i]] + 1;
        parent[f] = order[i];
        parent_edge[f] = e;
        order.push_back(f);
      }
  for (std::size_t k = 0; k < split.leftover.size(); ++k) {
    const int l = split.leftover[k];
    flip(edge_bits[l], offset + k);
    int x = g.faces[l][0], y = g.faces[l][1];
    while (x != y) {
      if (depth[x] < depth[y]) std::swap(x, y);
      flip(edge_bits[parent_edge[x]], offset + k);
      x = parent[x];
    }
  }
}

// Angle-weighted vertex normals (outward for an outward-oriented surface).
std::vector<Vec3> vertex_normals(const SurfaceMesh& s) {
  std::vector<Vec3> normals(s.vertices.size(), Vec3::Zero());
  for (const auto& f : s.faces) {
    const Vec3 n = (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]);
    if (n.norm() == 0) continue;
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = s.vertices[f[(k + 1) % 3]] - s.vertices[f[k]];
      const Vec3 w = s.vertices[f[(k + 2) % 3]] - s.vertices[f[k]];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      normals[f[k]] += angle * n.normalized();
    }
  }
  for (Vec3& n : normals)
    if (n.norm() > 0) n.normalize();
  return normals;
}

// The edge between two neighbouring vertices.
int edge_between(const EdgeGraph& g, int v, int w) {
  for (int k = g.first[v]; k < g.first[v + 1]; ++k)
    if (g.neighbour[k].first == w) return g.neighbour[k].second;
  return -1;
}

// Unit normal of a face (zero for a degenerate one).
Vec3 face_normal(const SurfaceMesh& s, int f) {
  const auto& t = s.faces[f];
  const Vec3 n = (s.vertices[t[1]] - s.vertices[t[0]]).cross(s.vertices[t[2]] - s.vertices[t[0]]);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
}

// The loop moved by `side` (+1 out, -1 in) by `fraction` of each vertex's shortest edge, along
// the vertex normals, or (`crease`) along the sum of the normals of the faces on the loop's two
// edges at each vertex: a direction that bisects the dihedral wedges of those edges, where a
// vertex normal can leave a narrow crease's wedge.
Polyline pushoff(const SurfaceMesh& s, const EdgeGraph& g, const std::vector<Vec3>& normals,
                 const std::vector<int>& vertices, double side, double fraction, bool crease,
                 double absolute = 0) {
  Polyline out;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int v = vertices[i];
    double shortest = kInfinity;
    for (int k = g.first[v]; k < g.first[v + 1]; ++k)
      shortest = std::min(shortest, g.length[g.neighbour[k].second]);
    Vec3 direction = normals[v];
    if (crease) {
      direction = Vec3::Zero();
      for (int w : {vertices[(i + n - 1) % n], vertices[(i + 1) % n]}) {
        const int e = edge_between(g, v, w);
        if (e >= 0) direction += face_normal(s, g.faces[e][0]) + face_normal(s, g.faces[e][1]);
      }
      if (direction.norm() > 0) direction.normalize();
    }
    const double offset = absolute > 0 ? absolute : fraction * shortest;
    out.push_back(s.vertices[v] + side * offset * direction);
  }
  return out;
}

// The vertex normals averaged over each vertex's neighbours `rounds` times: the surface's
// direction beyond a scan's noise.
std::vector<Vec3> smoothed_normals(const EdgeGraph& g, std::vector<Vec3> normals, int rounds) {
  for (int r = 0; r < rounds; ++r) {
    std::vector<Vec3> next(normals.size(), Vec3::Zero());
    for (std::size_t v = 0; v + 1 < g.first.size(); ++v) {
      Vec3 sum = normals[v];
      for (int k = g.first[v]; k < g.first[v + 1]; ++k) sum += normals[g.neighbour[k].first];
      next[v] = sum.norm() > 0 ? Vec3(sum.normalized()) : normals[v];
    }
    normals = std::move(next);
  }
  return normals;
}

// Is the closed polygon in the solid's interior (exactly: no segment meets the surface, the first
// vertex inside)?
bool closed_polygon_inside(const SurfaceQueries& q, const Polyline& closed) {
  for (std::size_t i = 0; i < closed.size(); ++i)
    if (q.segment_meets_surface(closed[i], closed[(i + 1) % closed.size()])) return false;
  return q.contains(closed.front());
}

// Is the closed polygon wholly outside the solid (exactly: no segment meets the surface, the first
// vertex outside)?
bool closed_polygon_outside(const SurfaceQueries& q, const Polyline& closed) {
  for (std::size_t i = 0; i < closed.size(); ++i)
    if (q.segment_meets_surface(closed[i], closed[(i + 1) % closed.size()])) return false;
  return !q.contains(closed.front());
}

// The pushoff to `side`, checked to lie on that side: along the smoothed, then the plain vertex
// normals by 0.3 or 0.15 of
// the loop's length / (2 pi) (its radius, were it a circle: beyond a scan's small folds), then by
// half of each vertex's shortest edge or less, then along the crease directions (the first
// checked one; the last tried when none is).
Polyline checked_pushoff(const SurfaceMesh& s, const EdgeGraph& g, const SurfaceQueries& q,
                         const std::vector<Vec3>& normals, const std::vector<Vec3>& smooth,
                         const std::vector<int>& vertices, double length, double side) {
  Polyline curve;
  for (const std::vector<Vec3>* directions : {&smooth, &normals})
    for (double radius_fraction : {0.3, 0.15}) {
      curve = pushoff(s, g, *directions, vertices, side, 0, false,
                      radius_fraction * length / (2 * std::numbers::pi));
      if (side < 0 ? closed_polygon_inside(q, curve) : closed_polygon_outside(q, curve))
        return curve;
    }
  for (bool crease : {false, true})
    for (double fraction : {0.5, 0.2, 0.05, 0.01, 0.002}) {
      curve = pushoff(s, g, normals, vertices, side, fraction, crease);
      if (side < 0 ? closed_polygon_inside(q, curve) : closed_polygon_outside(q, curve))
        return curve;
    }
  return curve;
}

// The loop moved into the material along the inward `normals` (the vertex normals, or smoothed
// ones on a noisy scan) towards the middle of the material:
// at each vertex, as deep as the distance to the surface keeps up with the depth (to 0.7 of it,
// found by doubling and bisection), then the first of the fractions 1, 3/4, 1/2, 1/4 of those
// depths whose polygon is checked inside. A vertex that cannot be moved in (a scan's fold) is
// left out.
InteriorLoop interior_loop(const SurfaceMesh& s, const EdgeGraph& g, const SurfaceQueries& q,
                           const std::vector<Vec3>& normals, const SurfaceHomologyLoop& loop,
                           double diagonal) {
  std::vector<double> depth;
  for (int v : loop.vertices) {
    const Vec3 p = s.vertices[v];
    const Vec3 in = -normals[v];
    double shortest = kInfinity;
    for (int k = g.first[v]; k < g.first[v + 1]; ++k)
      shortest = std::min(shortest, g.length[g.neighbour[k].second]);
    const auto straight = [&](double t) { return q.distance(p + t * in) >= 0.7 * t; };
    // From a tenth of the loop's radius (were it a circle), beyond a scan's noise, or less.
    double lo = 0.1 * loop.length / (2 * std::numbers::pi);
    while (lo > 0.05 * shortest && !(straight(lo) && q.contains(p + lo * in))) lo /= 4;
    if (!(straight(lo) && q.contains(p + lo * in))) {
      depth.push_back(0);
      continue;
    }
    while (2 * lo < diagonal && straight(2 * lo)) lo *= 2;
    double hi = 2 * lo;
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (lo + hi);
      (straight(mid) ? lo : hi) = mid;
    }
    depth.push_back(lo);
  }
  InteriorLoop h;
  for (double fraction : {1.0, 0.75, 0.5, 0.25}) {
    Polyline points;
    for (std::size_t i = 0; i < loop.vertices.size(); ++i)  // vertices left on the surface: out
      if (depth[i] > 0)
        points.push_back(s.vertices[loop.vertices[i]] -
                         fraction * depth[i] * normals[loop.vertices[i]]);
    if (points.size() < 3) break;
    const bool inside = closed_polygon_inside(q, points);
    if (inside || fraction == 1.0) {
      h.points = points;
      h.inside = inside;
    }
    if (inside) break;
  }
  if (h.inside) {
    Polyline ring = h.points;
    ring.push_back(ring.front());
    h.clearance = polyline_surface_distance(q, ring);
  }
  return h;
}

}  // namespace

std::size_t HandleAnalysis::count(SurfaceLoopKind kind) const {
  return static_cast<std::size_t>(std::count_if(
      loops.begin(), loops.end(), [kind](const SurfaceHomologyLoop& l) { return l.kind == kind; }));
}

HandleAnalysis find_handles(const SurfaceMesh& surface, const HandleOptions& options) {
  if (surface.vertices.empty() || surface.faces.empty())
    throw InputError("handles: the surface has no faces");
  const EdgeGraph g = edge_graph(surface);
  const std::size_t n = surface.vertices.size(), face_count = surface.faces.size();
  HandleAnalysis result;
  Box box{surface.vertices.front(), surface.vertices.front()};
  for (const Vec3& p : surface.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  const double diagonal = box.diagonal();
  result.min_tunnel_size =
      options.min_tunnel_size > 0 ? options.min_tunnel_size : kDefaultMinTunnelFraction * diagonal;

  // Components and their genus from the Euler characteristic V - E + F = 2 - 2g.
  UnionFind parts(n);
  for (const auto& e : g.ends) {
    const std::size_t a = parts.find(e[0]), b = parts.find(e[1]);
    if (a != b) parts.unite_roots(a, b);
  }
  std::vector<long> chi(n, 0);
  std::vector<char> used(n, 0);
  for (const auto& f : surface.faces) {
    ++chi[parts.find(f[0])];
    for (int v : f) used[v] = 1;
  }
  for (const auto& e : g.ends) --chi[parts.find(e[0])];
  for (std::size_t v = 0; v < n; ++v)
    if (used[v]) ++chi[parts.find(v)];
  std::vector<int> roots;  // the lowest vertex of each component with genus > 0
  std::vector<char> seen(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const std::size_t r = parts.find(v);
    if (seen[r]) continue;
    seen[r] = 1;
    ++result.components;
    const long genus = (2 - chi[r]) / 2;
    result.genus += static_cast<int>(genus);
    if (genus > 0) roots.push_back(static_cast<int>(v));
  }
  if (result.genus == 0) return result;

  // The classes' coordinates from the first base of each component.
  const std::size_t rank = 2 * static_cast<std::size_t>(result.genus);
  const std::size_t words = (rank + 63) / 64;
  std::vector<Bits> edge_bits(g.ends.size(), Bits(words, 0));
  std::vector<TreeCotree> first_splits;
  std::size_t offset = 0;
  for (int root : roots) {
    first_splits.push_back(tree_cotree(g, root, face_count));
    add_dual_cycles(g, first_splits.back(), face_count, offset, edge_bits);
    offset += first_splits.back().leftover.size();
  }
  if (offset != rank) throw InputError("handles: the surface is not a closed manifold surface");

  // Greedy systems of loops from base points spread by farthest-point sampling.
  std::vector<Candidate> candidates;
  std::vector<int> stamp(n, -1);
  int mark = 0;
  for (std::size_t c = 0; c < roots.size(); ++c) {
    std::vector<double> nearest_base(n, kInfinity);
    const TreeCotree* split = &first_splits[c];
    TreeCotree next;
    for (int b = 0; b < std::max(1, options.base_points); ++b) {
      if (b > 0) {
        int farthest = -1;
        for (std::size_t v = 0; v < n; ++v)
          if (nearest_base[v] != kInfinity && nearest_base[v] > 0 &&
              (farthest < 0 || nearest_base[v] > nearest_base[farthest]))
            farthest = static_cast<int>(v);
        if (farthest < 0) break;
        next = tree_cotree(g, farthest, face_count);
        split = &next;
      }
      for (std::size_t v = 0; v < n; ++v)
        nearest_base[v] = std::min(nearest_base[v], split->tree.distance[v]);
      for (int e : split->leftover)
        candidates.push_back(tree_loop(g, split->tree, e, stamp, mark++, edge_bits, words));
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.length < y.length; });

  // The shortest independent ones (Gaussian elimination over Z2).
  std::vector<std::pair<std::size_t, Bits>> pivots;  // (pivot bit, reduced row)
  std::vector<const Candidate*> basis;
  for (const Candidate& c : candidates) {
    if (basis.size() == rank) break;
    Bits row = c.bits;
    for (const auto& [pivot, reduced] : pivots)
      if ((row[pivot / 64] >> (pivot % 64)) & 1)
        for (std::size_t w = 0; w < words; ++w) row[w] ^= reduced[w];
    if (is_zero(row)) continue;
    std::size_t pivot = 0;
    while (!((row[pivot / 64] >> (pivot % 64)) & 1)) ++pivot;
    pivots.push_back({pivot, row});
    basis.push_back(&c);
  }

  // Kinds by the linking numbers of the pushoffs (inner of i with outer of j).
  const std::vector<Vec3> normals = vertex_normals(surface);
  const std::vector<Vec3> smooth = smoothed_normals(g, normals, 4);
  const SurfaceQueries queries(surface);
  std::vector<Polyline> inner, outer;
  for (const Candidate* c : basis) {
    inner.push_back(
        checked_pushoff(surface, g, queries, normals, smooth, c->vertices, c->length, -1));
    outer.push_back(
        checked_pushoff(surface, g, queries, normals, smooth, c->vertices, c->length, +1));
  }
  const std::size_t m = basis.size();
  std::vector<std::vector<int>> lk(m, std::vector<int>(m, 0));  // 1: links (or undefined)
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      const LinkingResult r = linking_number(inner[i], outer[j]);
      lk[i][j] = r.curves_intersect ? 1 : r.linking_number;
    }
  for (std::size_t i = 0; i < m; ++i) {
    if (basis[i]->length < result.min_tunnel_size) {
      ++result.spurious_loops;
      continue;
    }
    bool row_zero = true, column_zero = true;
    for (std::size_t j = 0; j < m; ++j) {
      row_zero = row_zero && lk[i][j] == 0;
      column_zero = column_zero && lk[j][i] == 0;
    }
    SurfaceHomologyLoop loop;
    loop.kind = row_zero      ? SurfaceLoopKind::kHandle
                : column_zero ? SurfaceLoopKind::kTunnel
                              : SurfaceLoopKind::kMixed;
    loop.vertices = basis[i]->vertices;
    for (int v : loop.vertices) loop.points.push_back(surface.vertices[v]);
    loop.length = basis[i]->length;
    result.loops.push_back(std::move(loop));
    if (row_zero) continue;
    InteriorLoop h = interior_loop(surface, g, queries, normals, result.loops.back(), diagonal);
    if (!h.inside) h = interior_loop(surface, g, queries, smooth, result.loops.back(), diagonal);
    h.surface_loop = result.loops.size() - 1;
    for (std::size_t j = 0; j < m && h.lk_handle_loop == 0 && h.points.size() >= 3; ++j) {
      bool handle_j = true;
      for (std::size_t k = 0; k < m; ++k) handle_j = handle_j && lk[j][k] == 0;
      if (!handle_j) continue;
      const LinkingResult r = linking_number(h.points, outer[j]);
      if (!r.curves_intersect) h.lk_handle_loop = r.linking_number;
    }
    result.interior.push_back(std::move(h));
  }
  return result;
}

}  // namespace cagebench
