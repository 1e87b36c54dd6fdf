#pragma once
// Caging-Loop-Generation (Algorithm 3): closed edge loops on the object's surface around a
// narrow part, grown in geodesic order from a start point until the growing front meets itself.

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace cagebench {

// The edge graph of a closed triangle surface, prepared once and reused for many loops.
class SurfaceGraph {
 public:
  // Requires a closed manifold mesh (every vertex's faces form one fan); InputError otherwise.
  explicit SurfaceGraph(const SurfaceMesh& mesh);
  ~SurfaceGraph();
  SurfaceGraph(SurfaceGraph&&) noexcept;
  SurfaceGraph& operator=(SurfaceGraph&&) noexcept;

  const SurfaceMesh& mesh() const;
  // Index of the vertex nearest to `p` (Euclidean; the lowest index among equals).
  int nearest_vertex(const Vec3& p) const;

  struct Data;
  const Data& data() const { return *data_; }

 private:
  std::unique_ptr<Data> data_;
};

struct LoopGrowthOptions {
  std::size_t max_candidates = 5000;  // stop after this many rejected candidates
};

struct SurfaceLoopResult {
  bool found = false;
  Loop loop;                         // on the surface: one closed tool curve (front == back)
  std::vector<int> vertices;         // the loop's surface vertices, in order (not repeated)
  double length = 0;                 // metres
  int start_vertex = -1;             // v0, the surface vertex nearest to the start point
  std::size_t candidates_tried = 0;  // loops formed and handed to `accept`
};

// Grows the marked region from the vertex nearest to `start` in order of edge-path (Dijkstra)
// distance. Whenever the vertex being marked joins two separate stretches of the marked front, the
// cycle through it (its shortest-path-tree path, the joining edge, and the tree path of the
// neighbour across the front) is a candidate; its vertices go to `accept` in growth order and the
// first accepted one is returned. Each candidate costs the length of its loop.
SurfaceLoopResult grow_caging_loop(const SurfaceGraph& graph, const Vec3& start,
                                   const std::function<bool(const std::vector<int>&)>& accept,
                                   const LoopGrowthOptions& options = {});

// Length of a closed polyline (the segment from back() to front() included when they differ).
double closed_length(const Polyline& points);

}  // namespace cagebench
