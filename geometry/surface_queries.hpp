#pragma once
// Distance, side and intersection queries against a closed triangle surface: nearest points
// through a triangle BVH, the exact side test and the ball and segment tests through CGAL's AABB
// tree. Each structure is built on its first use, then shared by any number of queries.

#include "cagebench/geometry/types.hpp"

#include <limits>
#include <memory>
#include <vector>

namespace cagebench {

class TriangleBvh;

// Queries against the triangles of a surface. Built once, then queried from any number of
// threads (all queries are const). The distance queries (distance, closest_point, nearest,
// distances, min_distance_along, climb) use the surface as a triangle soup, so a non-manifold
// surface (a mesher's boundary can pinch at a thin part) is fine for them. The others (contains,
// ball_is_clear, segment_meets_surface, segment_distance) need a closed manifold triangle
// surface and throw InputError for a non-manifold one.
class SurfaceQueries {
 public:
  // Keeps the surface for the queries. Throws InputError for a surface without vertices or
  // faces, or with an out-of-range face index.
  explicit SurfaceQueries(const SurfaceMesh& surface);
  ~SurfaceQueries();
  SurfaceQueries(SurfaceQueries&&) noexcept;
  SurfaceQueries& operator=(SurfaceQueries&&) noexcept;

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

  // The least distance to the surface over the points of segment [a, b]: the distance between
  // the segment and the triangles, up to rounding (0 when the segment passes through a triangle,
  // decided in floating point; segment_distance decides it exactly, on a manifold surface).
  double min_distance_along(const Vec3& a, const Vec3& b) const;

  // min_distance_along over every segment of a polyline (a single point: its distance).
  double min_distance_along(const Polyline& path) const;

  // True when p lies in the closed solid bounded by the surface (exact ray-parity test; points
  // on the surface count as in).
  bool contains(const Vec3& p) const;

  // Climbs from `start` (inside the solid) towards a local maximum of the distance to the
  // surface: each step moves away from the nearest surface point (or along the bisector of two
  // nearest points on the medial axis, or along an axis) by `first_step` at first (0: a quarter
  // of the distance), never more than a quarter of the current distance, and only when the
  // distance grows; failed steps are halved, successful ones doubled. Stops when the step falls
  // below `tolerance`. Returns the points visited, `start` first; their distances increase
  // strictly.
  Polyline climb(const Vec3& start, double tolerance, double first_step = 0) const;

  // True when no point of the surface lies within `radius` of `centre` (dist > radius). Cheap
  // when the answer is clearly yes: only the tree nodes near the ball are visited.
  bool ball_is_clear(const Vec3& centre, double radius) const;

  // The triangle hierarchy behind the distance queries (built on first use; shared).
  const TriangleBvh& bvh() const;

  // Exact: does the closed segment ab meet the surface (touching counts)?
  bool segment_meets_surface(const Vec3& a, const Vec3& b) const;

  // The distance between the segment ab and the surface: exactly 0 when they meet, otherwise
  // min_distance_along(a, b). `upper`, when given, must be an upper bound on that distance (it
  // only speeds up the search).
  double segment_distance(const Vec3& a, const Vec3& b,
                          double upper = std::numeric_limits<double>::infinity()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The least segment_distance over the segments of `path` (a single point: its distance).
double polyline_surface_distance(const SurfaceQueries& surface, const Polyline& path);

// True when every point of `path` is farther than `t` from the surface, proven with ball tests:
// a piece of length L with midpoint m is clear when the ball of radius t + L/2 about m is (the
// distance is 1-Lipschitz); pieces that fail are halved, up to `max_depth` times. False means
// "not proven".
bool polyline_clear_of_surface(const SurfaceQueries& surface, const Polyline& path, double t,
                               int max_depth = 4);

}  // namespace cagebench
