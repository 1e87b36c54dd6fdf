#pragma once
// Distance, side and intersection queries against a closed triangle surface (an AABB tree built
// once, then shared by any number of queries).

#include "cagebench/certificate/loop.hpp"
#include "cagebench/geometry/types.hpp"

#include <limits>
#include <memory>

namespace cagebench {

class SurfaceQueries {
 public:
  // Builds the AABB tree of `mesh`, a closed triangle surface (not checked here; see
  // require_solid_surface). Throws InputError for an empty mesh or an out-of-range face index.
  explicit SurfaceQueries(const SurfaceMesh& mesh);
  ~SurfaceQueries();
  SurfaceQueries(SurfaceQueries&&) noexcept;
  SurfaceQueries& operator=(SurfaceQueries&&) noexcept;

  // Euclidean distance from p to the surface.
  double distance(const Vec3& p) const;

  // True when p lies in the closed solid bounded by the surface (on the surface counts).
  bool inside(const Vec3& p) const;

  // True when no point of the surface lies within `radius` of `centre` (dist > radius). Cheap
  // when the answer is clearly yes: only the tree nodes near the ball are visited.
  bool ball_is_clear(const Vec3& centre, double radius) const;

  // Exact: does the closed segment ab meet the surface (touching counts)?
  bool segment_meets_surface(const Vec3& a, const Vec3& b) const;

  // The distance between the segment ab and the surface: 0 when they meet, otherwise the least
  // over the triangles near the segment of the segment-triangle distance (attained at an end of
  // the segment or between the segment and a triangle edge). Floating point. `upper`, when
  // given, must be an upper bound on that distance (it only speeds up the search).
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
