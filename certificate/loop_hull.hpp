#pragma once
// S(l): the convex hull of a caging loop (Section V-C), with exact membership tests, its
// diameter, the S(l)-avoiding augmentations of a path (Algorithm 7's Construct-Augmentation and
// a radial alternative) and a sound upper bound on the loop's reach rho(l).

#include "cagebench/certificate/loop.hpp"
#include "cagebench/geometry/types.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace cagebench {

// An upper bound on rho = max over x in S(l) of dist(x, Gamma), from a covering of S(l).
struct ReachBound {
  double upper = 0;              // rho <= upper (sound)
  double lower = 0;              // the largest distance found at a sample in S(l)
  Vec3 farthest = Vec3::Zero();  // that sample: where a ball of radius `lower` fits
  std::size_t samples = 0;       // distance evaluations used
};

class LoopHull {
 public:
  // The convex hull of `points`. Throws InputError when the points do not span a plane (fewer
  // than three points that are not collinear). A planar point set gives a flat hull (a polygon).
  explicit LoopHull(const Polyline& points);
  ~LoopHull();
  LoopHull(LoopHull&&) noexcept;
  LoopHull& operator=(LoopHull&&) noexcept;

  // 3 for a solid hull, 2 for a flat one.
  int dimension() const;

  // The hull's corner points (exact copies of input points).
  const std::vector<Vec3>& vertices() const;

  // Triangles covering the hull's boundary (dimension 3) or the flat polygon itself (dimension 2),
  // as indices into vertices().
  const std::vector<std::array<int, 3>>& triangles() const;

  // Exact: does the closed set S(l) contain p (on a flat hull: p in the polygon's plane and in it)?
  bool contains(const Vec3& p) const;

  // Exact: does the closed segment ab meet S(l)?
  bool meets_segment(const Vec3& a, const Vec3& b) const;

  // Exact: does the polyline meet S(l) anywhere?
  bool meets_polyline(const Polyline& path) const;

  // diam(S(l)): the largest distance between two hull corners (the value comparing every pair
  // gives, found by branch and bound over a tree of boxes: about O(h log h) for h corners).
  double diameter() const;

  // The mean of the hull's corners.
  Vec3 centroid() const;

  // A lower bound on dist(p, S(l)) (0 or less inside): the largest signed distance to a face
  // plane (in the hull's plane, to an edge line, for a flat hull). Floating point.
  double distance_lower_bound(const Vec3& p) const;

  // Algorithm 7's augmentation: the hull scaled by 2 about its centroid is M; the path joins u to
  // the corner of M closest to u, walks M's edges (fewest edges, breadth-first) to the corner of M
  // closest to v, and ends at v. Empty when u or v lies in S(l) or when a piece of that path meets
  // S(l) (checked exactly).
  std::optional<Polyline> scaled_hull_augmentation(const Vec3& u, const Vec3& v) const;

  // An alternative augmentation: straight out from the centroid through u to a sphere far beyond
  // the hull, along a great circle of that sphere to the ray through v, and back in to v. Empty
  // when u or v lies in S(l) or a piece meets S(l) (checked exactly).
  std::optional<Polyline> radial_augmentation(const Vec3& u, const Vec3& v) const;

  // Sound upper bound on rho(l) = max over x in S(l) of dist(x, gamma): branch and bound over
  // cubes (squares in the plane of a flat hull) covering S(l), using that dist(., gamma) is
  // 1-Lipschitz: every point of a cell with centre c and half-diagonal r is within r of c, so
  // dist <= dist(c) + r there. Cells that cannot meet S(l) are dropped; refinement stops when the
  // bound is within `tolerance` of the best point found, or as soon as the question "is rho(l)
  // below `decide`?" is settled: the upper bound falls below it or a point of S(l) reaches it
  // (the bounds stay sound, only less tight). Refinement also stops after 500,000 cells or
  // 1e9 distance and plane evaluations (the bound then sound but looser), so its work is
  // bounded for any loop; loop_reach_bound (certificate/loop_reach.hpp) keeps long loops
  // within that. `gamma` must not be empty.
  ReachBound reach_bound(const std::vector<Segment>& gamma, double tolerance,
                         double decide = -1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cagebench
