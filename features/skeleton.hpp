#pragma once
// Curve skeleton of a closed surface with a local size at every skeleton vertex: the graph G of
// section VI-B on which double forks are searched.

#include "cagebench/geometry/types.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace cagebench {

// A geometric graph inside the object. size[i] is the distance of vertices[i] to the surface
// (0 when the vertex lies outside the surface); an edge's size is the smaller size of its ends.
// After skeletonize() the edges form a forest (a tree for a connected surface).
struct Skeleton {
  std::vector<Vec3> vertices;
  std::vector<double> size;
  std::vector<std::array<int, 2>> edges;  // (a, b) with a < b, sorted
};

struct SkeletonOptions {
  // Skeleton edges shorter than this are collapsed while contracting (mesh units); 0 takes
  // CGAL's default, 0.002 of the bounding-box diagonal. Smaller values give denser skeletons.
  double min_edge_length = 0;
  // Upper bound on the mean-curvature-flow contraction steps.
  int max_iterations = 500;
  // Weight of the curvature flow against staying near the surface (CGAL's omega_H, CGAL default
  // 0.1); larger values give a better skeleton, more slowly.
  double quality_speed_tradeoff = 0.3;
  // Weight pulling the contraction towards the medial axis (CGAL's omega_P, CGAL default 0.2).
  // With CGAL's defaults the skeleton of thin curled parts (the elephant's trunk) leaves the
  // surface; these defaults keep it inside.
  double medially_centered_speed_tradeoff = 0.6;
};

// What skeletonize() did, counted.
struct SkeletonStats {
  std::size_t graph_edges = 0;    // edges of CGAL's skeleton before the cycles were cut
  std::size_t removed_edges = 0;  // edges cut to make a maximum spanning forest
  std::size_t components = 0;     // trees of the forest
};

// The mean-curvature-flow curve skeleton (CGAL Mean_curvature_flow_skeletonization) of a closed,
// manifold triangle surface, each vertex sized by its distance to the surface (AABB tree), its
// cycles cut to a maximum spanning forest by edge size (ties by vertex indices). The surface may
// self-intersect. Deterministic. Throws InputError when the mesh is empty, open or non-manifold.
Skeleton skeletonize(const SurfaceMesh& mesh, const SkeletonOptions& options = {},
                     SkeletonStats* stats = nullptr);

// The edges of a maximum spanning forest of the graph (vertex_count, edges) where edge e weighs
// weight[e]; ties are broken by the smaller (min, max) vertex pair. Returns them as (a, b) with
// a < b, sorted. Self-loops and repeated edges are dropped.
std::vector<std::array<int, 2>> maximum_spanning_forest(
    std::size_t vertex_count, const std::vector<std::array<int, 2>>& edges,
    const std::vector<double>& weight);

}  // namespace cagebench
