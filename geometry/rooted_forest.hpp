#pragma once
// A forest (an acyclic graph) rooted per tree, with depth, parent and component queries,
// ancestor tests and the paths between two vertices of a tree.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

// The forest rooted per tree at its smallest vertex; each vertex's children are visited in the
// order of its edges (depth first), which fixes the entry and exit times. Immutable once built.
class RootedForest {
 public:
  // Roots the forest on vertices 0 .. vertex_count - 1 with the given edges. Throws InputError,
  // its message starting with `what`, when an edge refers to a missing vertex or the edges close
  // a cycle.
  RootedForest(std::size_t vertex_count, const std::vector<std::array<int, 2>>& edges,
               const std::string& what);

  // A neighbour of a vertex and the index of the edge that leads to it.
  struct Neighbour {
    int vertex;
    int edge;
  };

  // The number of vertices.
  std::size_t size() const { return n_; }
  // The number of edges at x.
  int degree(int x) const { return static_cast<int>(offset_[x + 1] - offset_[x]); }
  // The neighbours of x, in the order of the edges.
  const Neighbour* begin(int x) const { return neighbours_.data() + offset_[x]; }
  const Neighbour* end(int x) const { return neighbours_.data() + offset_[x + 1]; }
  // The index of x's tree (trees numbered by their roots).
  int component(int x) const { return component_[x]; }
  // x's parent (-1 at a root) and the edge to it (-1 at a root).
  int parent(int x) const { return parent_[x]; }
  int parent_edge(int x) const { return parent_edge_[x]; }
  // The number of edges between x and its root.
  int depth(int x) const { return depth_[x]; }
  // Depth-first entry and exit times of x: a's subtree holds exactly the vertices whose times
  // nest within a's.
  int tin(int x) const { return tin_[x]; }
  int tout(int x) const { return tout_[x]; }

  // True when a is x or an ancestor of x.
  bool is_ancestor(int a, int x) const { return tin_[a] <= tin_[x] && tout_[x] <= tout_[a]; }

  // The lowest common ancestor of a and b (same tree).
  int lca(int a, int b) const {
    while (!is_ancestor(a, b)) a = parent_[a];
    return a;
  }

  // True when x lies on the tree path a -> b whose lowest common ancestor is top.
  bool on_path(int x, int a, int b, int top) const {
    return is_ancestor(top, x) && (is_ancestor(x, a) || is_ancestor(x, b));
  }

  // The vertices of the tree path from a to b (same tree), a first and b last.
  std::vector<int> path(int a, int b) const;

 private:
  std::size_t n_;
  std::vector<std::size_t> offset_;
  std::vector<Neighbour> neighbours_;
  std::vector<int> parent_, parent_edge_, depth_, tin_, tout_, component_;
};

}  // namespace cagebench
