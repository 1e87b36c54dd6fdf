#pragma once
// Nearest-triangle queries over a triangle soup: a bounding volume hierarchy with exact pruning.

#include "cagebench/geometry/types.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace cagebench {

// A bounding volume hierarchy (axis-aligned boxes, median splits) over the triangles of a surface,
// for exact nearest-point queries: a query visits boxes nearest first and skips every box farther
// than the best triangle found, so the answer is the true nearest point of the union of the
// triangles (up to floating-point rounding). Immutable once built; queries are const and can run
// from any number of threads.
class TriangleBvh {
 public:
  // The nearest point of the surface to a query point.
  struct Nearest {
    Vec3 point = Vec3::Zero();
    double squared_distance = 0;
    int triangle = -1;  // index into the surface's faces
  };

  // Builds the hierarchy over surface.faces (degenerate triangles are fine). Empty surfaces give
  // an empty hierarchy, whose queries return triangle -1 at infinite distance.
  explicit TriangleBvh(const SurfaceMesh& surface);

  // The nearest point of the triangles to q.
  Nearest nearest(const Vec3& q) const;

  // The same, seeded with the triangle `hint` (a face index, e.g. a nearby point's nearest
  // triangle): its distance to q bounds the search from the start. The answer is the nearest
  // point whatever the hint; only the work depends on it. hint < 0: no hint.
  Nearest nearest(const Vec3& q, int hint) const;

  // The distance between the segment [a, b] and the union of the triangles (0 when the segment
  // passes through one; a == b: the point's distance), up to rounding: the exact minimum over
  // the segment's points of their distance to the triangles. `upper`, when finite, must be at
  // least that distance; it only makes the search faster.
  double segment_distance(const Vec3& a, const Vec3& b,
                          double upper = std::numeric_limits<double>::infinity()) const;

  // The least lateral distance from c to the triangles' points within `half_thickness` of the
  // plane through c with unit normal n: over every point x of a triangle with
  // |n.(x - c)| <= half_thickness, the distance from c to x's projection on the plane (with
  // half_thickness 0: the distance from c to the plane's cut through the surface). Infinity when
  // no triangle reaches the slab. The closed cylinder of that radius (less rounding) and half
  // height about c and n meets no triangle. Once a value below `stop_below` is found the search
  // stops and returns it (some value below stop_below, not necessarily the least).
  double slab_lateral_distance(const Vec3& c, const Vec3& n, double half_thickness,
                               double stop_below = 0) const;

  std::size_t triangle_count() const { return triangle_index_.size(); }

 private:
  // A node bounds its triangles twice: by an axis-aligned box and by a puck (a slab along the
  // patch's mean normal, cut by a cylinder around it), which hugs a flat patch far more tightly
  // than a box when the patch is tilted. Either distance is a lower bound; the larger is used.
  struct Node {
    double lo[3], hi[3];
    double normal[3], slab_min, slab_max;  // n . x over the node's corners
    double centre[3], radius;              // lateral distance of the corners from the axis
    std::int32_t first;  // leaf: first triangle slot; inner node: index of the left child
    std::int32_t count;  // leaf: number of triangles (> 0); inner node: 0, right child first + 1
  };
  void build(int node, int begin, int end, int depth, std::vector<std::array<double, 3>>& centroid,
             std::vector<int>& order, const std::vector<std::array<double, 6>>& boxes_of_faces);

  std::vector<Node> nodes_;
  std::vector<std::array<Vec3, 3>> corners_;  // triangles in leaf order
  std::vector<int> triangle_index_;           // face index of each slot
  std::vector<int> slot_of_triangle_;         // inverse of triangle_index_
};

}  // namespace cagebench
