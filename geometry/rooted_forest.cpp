#include "cagebench/geometry/rooted_forest.hpp"

#include "cagebench/base/error.hpp"

#include <utility>

namespace cagebench {

RootedForest::RootedForest(std::size_t vertex_count, const std::vector<std::array<int, 2>>& edges,
                           const std::string& what)
    : n_(vertex_count) {
  // Adjacency in compressed rows; each entry carries the edge index.
  offset_.assign(n_ + 1, 0);
  for (const auto& e : edges) {
    for (int x : e)
      if (x < 0 || static_cast<std::size_t>(x) >= n_)
        throw InputError(what + ": an edge refers to a missing vertex");
    ++offset_[e[0] + 1];
    ++offset_[e[1] + 1];
  }
  for (std::size_t i = 0; i < n_; ++i) offset_[i + 1] += offset_[i];
  neighbours_.resize(offset_[n_]);
  std::vector<std::size_t> fill(offset_.begin(), offset_.end() - 1);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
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
      if (depth_[y] >= 0) throw InputError(what + ": the graph has a cycle");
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

std::vector<int> RootedForest::path(int a, int b) const {
  const int top = lca(a, b);
  std::vector<int> up;
  for (int x = a; x != top; x = parent_[x]) up.push_back(x);
  up.push_back(top);
  std::vector<int> down;
  for (int x = b; x != top; x = parent_[x]) down.push_back(x);
  up.insert(up.end(), down.rbegin(), down.rend());
  return up;
}

}  // namespace cagebench
