#include "cagebench/certificate/surface_loops.hpp"

#include "cagebench/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>

namespace cagebench {

struct SurfaceGraph::Data {
  SurfaceMesh mesh;
  std::vector<int> offset;       // CSR: neighbours of v are neighbour[offset[v] .. offset[v+1])
  std::vector<int> neighbour;    // sorted per vertex
  std::vector<double> length;    // edge length, parallel to neighbour
  std::vector<int> link_offset;  // link edges (b, c) of faces (v, b, c), per vertex
  std::vector<std::pair<int, int>> link;
};

SurfaceGraph::SurfaceGraph(const SurfaceMesh& mesh) : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  d.mesh = mesh;
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<std::vector<int>> adjacency(n);
  std::vector<std::vector<std::pair<int, int>>> links(n);
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      adjacency[a].push_back(b);
      adjacency[a].push_back(c);
      links[a].push_back({b, c});
    }
  d.offset.assign(n + 1, 0);
  d.link_offset.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) {
    auto& adj = adjacency[v];
    std::sort(adj.begin(), adj.end());
    adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
    // On a closed manifold surface every vertex has as many neighbours as faces.
    if (adj.size() != links[v].size() || adj.size() < 3)
      throw InputError("surface loops need a closed manifold surface (vertex " + std::to_string(v) +
                       " has " + std::to_string(links[v].size()) + " faces and " +
                       std::to_string(adj.size()) + " neighbours)");
    d.offset[v + 1] = d.offset[v] + static_cast<int>(adj.size());
    d.link_offset[v + 1] = d.link_offset[v] + static_cast<int>(links[v].size());
    for (int u : adj) {
      d.neighbour.push_back(u);
      d.length.push_back((mesh.vertices[u] - mesh.vertices[v]).norm());
    }
    d.link.insert(d.link.end(), links[v].begin(), links[v].end());
  }
}

SurfaceGraph::~SurfaceGraph() = default;
SurfaceGraph::SurfaceGraph(SurfaceGraph&&) noexcept = default;
SurfaceGraph& SurfaceGraph::operator=(SurfaceGraph&&) noexcept = default;

const SurfaceMesh& SurfaceGraph::mesh() const {
  return data_->mesh;
}

int SurfaceGraph::nearest_vertex(const Vec3& p) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  const auto& vs = data_->mesh.vertices;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const double d = (vs[i] - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

double closed_length(const Polyline& points) {
  double total = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) total += (points[i + 1] - points[i]).norm();
  if (points.size() > 2) total += (points.front() - points.back()).norm();
  return total;
}

namespace {

// The cycle v -> ... -> lca <- ... <- u, closed by the edge (u, v).
std::vector<int> tree_cycle(int v, int u, const std::vector<int>& parent,
                            const std::vector<int>& depth) {
  std::vector<int> from_v{v}, from_u{u};
  int a = v, b = u;
  while (depth[a] > depth[b]) from_v.push_back(a = parent[a]);
  while (depth[b] > depth[a]) from_u.push_back(b = parent[b]);
  while (a != b) {
    from_v.push_back(a = parent[a]);
    from_u.push_back(b = parent[b]);
  }
  from_u.pop_back();  // the common ancestor is already in from_v
  from_v.insert(from_v.end(), from_u.rbegin(), from_u.rend());
  return from_v;
}

}  // namespace

SurfaceLoopResult grow_caging_loop(const SurfaceGraph& graph, const Vec3& start,
                                   const std::function<bool(const std::vector<int>&)>& accept,
                                   const LoopGrowthOptions& options) {
  const auto& g = graph.data();
  const int n = static_cast<int>(g.mesh.vertices.size());
  SurfaceLoopResult result;
  result.start_vertex = graph.nearest_vertex(start);
  if (result.start_vertex < 0) return result;

  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, inf);
  std::vector<int> parent(n, -1), depth(n, 0);
  std::vector<char> marked(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[result.start_vertex] = 0;
  queue.push({0.0, result.start_vertex});

  std::vector<int> local_nbrs, run_of;
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (marked[v] || dv > dist[v]) continue;

    // The marked neighbours of v fall into runs joined by marked link edges; two or more runs
    // mean v joins separate stretches of the front: the region's boundary meets itself here.
    local_nbrs.clear();
    for (int k = g.offset[v]; k < g.offset[v + 1]; ++k)
      if (marked[g.neighbour[k]]) local_nbrs.push_back(g.neighbour[k]);
    if (local_nbrs.size() >= 2) {
      std::vector<int> root(local_nbrs.size());
      std::iota(root.begin(), root.end(), 0);
      auto find = [&](int x) {
        while (root[x] != x) x = root[x] = root[root[x]];
        return x;
      };
      auto local = [&](int w) {
        auto it = std::lower_bound(local_nbrs.begin(), local_nbrs.end(), w);
        return (it != local_nbrs.end() && *it == w) ? static_cast<int>(it - local_nbrs.begin())
                                                    : -1;
      };
      std::size_t runs = local_nbrs.size();
      for (int k = g.link_offset[v]; k < g.link_offset[v + 1]; ++k) {
        const int a = local(g.link[k].first), b = local(g.link[k].second);
        if (a < 0 || b < 0) continue;
        const int ra = find(a), rb = find(b);
        if (ra != rb) {
          root[ra] = rb;
          --runs;
        }
      }
      if (runs >= 2) {
        const int parent_run = find(local(parent[v]));
        // For each other run, the neighbour that closes the shortest cycle.
        std::vector<std::pair<double, int>> best_of_run(local_nbrs.size(), {inf, -1});
        for (std::size_t i = 0; i < local_nbrs.size(); ++i) {
          const int r = find(static_cast<int>(i));
          if (r == parent_run) continue;
          const int u = local_nbrs[i];
          const double len = dist[u] + (g.mesh.vertices[u] - g.mesh.vertices[v]).norm();
          if (len < best_of_run[r].first) best_of_run[r] = {len, u};
        }
        std::sort(best_of_run.begin(), best_of_run.end());
        for (const auto& [len, u] : best_of_run) {
          if (u < 0) continue;
          if (result.candidates_tried >= options.max_candidates) return result;
          ++result.candidates_tried;
          const std::vector<int> cycle = tree_cycle(v, u, parent, depth);
          if (accept(cycle)) {
            Polyline points;
            for (int w : cycle) points.push_back(g.mesh.vertices[w]);
            points.push_back(points.front());
            result.found = true;
            result.length = closed_length(points);
            result.loop = Loop{{std::move(points)}};
            result.vertices = cycle;
            return result;
          }
        }
      }
    }

    marked[v] = 1;
    for (int k = g.offset[v]; k < g.offset[v + 1]; ++k) {
      const int u = g.neighbour[k];
      const double du = dv + g.length[k];
      if (!marked[u] && (du < dist[u] || (du == dist[u] && v < parent[u]))) {
        dist[u] = du;
        parent[u] = v;
        depth[u] = depth[v] + 1;
        queue.push({du, u});
      }
    }
  }
  return result;
}

}  // namespace cagebench
