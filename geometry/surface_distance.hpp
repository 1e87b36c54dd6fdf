#pragma once
// Distances to a closed surface: nearest points through a triangle BVH, inside tests by ray
// parity.

#include "cagebench/geometry/types.hpp"

#include <memory>
#include <vector>

namespace cagebench {

// Distance queries against the triangles of a surface. Built once, then queried from any number
// of threads (all queries are const).
class SurfaceDistance {
 public:
  // Builds the AABB tree over the surface's triangles, with accelerated distance queries. Throws
  // InputError for a surface without faces.
  explicit SurfaceDistance(const SurfaceMesh& surface);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

  // Euclidean distance from p to the nearest point of the surface.
  double distance(const Vec3& p) const;

  // The nearest point of the surface to p.
  Vec3 closest_point(const Vec3& p) const;

  // The nearest point of the surface to p, its distance and the index of its triangle (a face of
  // the surface). `hint_triangle` (a face index, typically a nearby point's answer; -1: none)
  // only makes the search faster: the answer is the same up to rounding.
  struct Nearest {
    Vec3 point = Vec3::Zero();
    double distance = 0;
    int triangle = -1;
  };
  Nearest nearest(const Vec3& p, int hint_triangle = -1) const;

  // Distances of many points, computed in parallel; result[i] belongs to points[i].
  std::vector<double> distances(const std::vector<Vec3>& points) const;

  // A lower bound m on the minimum distance to the surface over the segment [a, b], certified
  // with the 1-Lipschitz bound of the distance and within `tolerance` (> 0) of the true minimum.
  double min_distance_along(const Vec3& a, const Vec3& b, double tolerance) const;

  // min_distance_along over every segment of a polyline (a single point: its distance).
  double min_distance_along(const Polyline& path, double tolerance) const;

  // True when p is inside the closed surface (exact ray-parity test; points on it count as in).
  bool contains(const Vec3& p) const;

  // Climbs from `start` (inside the solid) towards a local maximum of the distance to the
  // surface: each step moves away from the nearest surface point (or along the bisector of two
  // nearest points on the medial axis, or along an axis) by `first_step` at first (0: a quarter
  // of the distance), never more than a quarter of the current distance, and only when the
  // distance grows; failed steps are halved, successful ones doubled. Stops when the step falls
  // below `tolerance`. Returns the points visited, `start` first; their distances increase
  // strictly.
  Polyline climb(const Vec3& start, double tolerance, double first_step = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cagebench
