#pragma once
// Distances between points and straight pieces: segments, polylines, lists of segments and
// triangles. One closed form each, shared by every stage.

#include "cagebench/geometry/types.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cagebench {

// A straight segment from a to b.
struct Segment {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double length() const { return (b - a).norm(); }
};

// The point of segment [a, b] nearest to p (a when the segment has zero length).
inline Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  if (!(length2 > 0)) return a;
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

// The squared Euclidean distance from p to segment [a, b] (to a when a == b).
inline double point_segment_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  return (closest_point_on_segment(p, a, b) - p).squaredNorm();
}

// The Euclidean distance from p to segment [a, b]: the square root of the squared distance.
inline double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  return std::sqrt(point_segment_squared_distance(p, a, b));
}

// The same for a Segment.
inline double point_segment_squared_distance(const Vec3& p, const Segment& s) {
  return point_segment_squared_distance(p, s.a, s.b);
}
inline double point_segment_distance(const Vec3& p, const Segment& s) {
  return point_segment_distance(p, s.a, s.b);
}

// The distance from p to the nearest of `segments` (infinity when there are none).
inline double distance_to_segments(const Vec3& p, const std::vector<Segment>& segments) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : segments) best = std::min(best, point_segment_squared_distance(p, s));
  return std::sqrt(best);
}

// The distance from p to the polyline: to its nearest segment, to its only point when it has
// one, infinity when it is empty.
inline double point_polyline_distance(const Vec3& p, const Polyline& line) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  if (line.size() == 1) return (line.front() - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    best = std::min(best, point_segment_squared_distance(p, line[i], line[i + 1]));
  return std::sqrt(best);
}

// The point of triangle abc nearest to p, by the Voronoi regions of its corners, edges and face
// (Ericson, Real-Time Collision Detection, 5.1.5). Degenerate triangles give the nearest point
// of their edges.
inline Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // zero area: the nearest of the three edges
    const Vec3 candidates[3] = {closest_point_on_segment(p, a, b),
                                closest_point_on_segment(p, b, c),
                                closest_point_on_segment(p, c, a)};
    const Vec3* best = &candidates[0];
    for (const Vec3& x : candidates)
      if ((x - p).squaredNorm() < (*best - p).squaredNorm()) best = &x;
    return *best;
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

}  // namespace cagebench
