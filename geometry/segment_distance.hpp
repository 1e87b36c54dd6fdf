#pragma once
// The closest points of two segments in space, and the distance between a segment and a
// triangle, in closed form.

#include "cagebench/geometry/distance.hpp"
#include "cagebench/geometry/types.hpp"

#include <algorithm>
#include <utility>

namespace cagebench {

// Parameters (s, t) in [0, 1] of the closest points p0 + s (p1 - p0) and q0 + t (q1 - q0) of the
// segments [p0, p1] and [q0, q1]. A segment whose squared length is at most 1e-24 counts as its
// first point; parallel segments (a * e - b^2 at most 1e-24) take s = 0, then the t nearest it.
inline std::pair<double, double> closest_segment_parameters(const Vec3& p0, const Vec3& p1,
                                                            const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a <= 1e-24 && e <= 1e-24) return {0, 0};
  if (a <= 1e-24) return {0, std::clamp(f / e, 0.0, 1.0)};
  const double c = d1.dot(r);
  if (e <= 1e-24) return {std::clamp(-c / a, 0.0, 1.0), 0};
  const double b = d1.dot(d2), denom = a * e - b * b;
  double s = denom > 1e-24 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return {s, t};
}

// The distance between the segments [p0, p1] and [q0, q1]: between their closest points.
inline double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                       const Vec3& q1) {
  const auto [s, t] = closest_segment_parameters(p0, p1, q0, q1);
  return (p0 + s * (p1 - p0) - (q0 + t * (q1 - q0))).norm();
}

// The squared distance between the segment [p, q] and the triangle (a, b, c): 0 when the segment
// passes through the triangle from one side of its plane to the other, otherwise the least of
// the ends' squared distances to the triangle and the segment's to its three edges (a segment
// that misses the triangle's interior comes nearest at an end or against an edge). Degenerate
// triangles give the distance to their edges.
inline double segment_triangle_squared_distance(const Vec3& p, const Vec3& q, const Vec3& a,
                                                const Vec3& b, const Vec3& c) {
  const Vec3 normal = (b - a).cross(c - a);
  const double sp = normal.dot(p - a), sq = normal.dot(q - a);
  if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) {
    const Vec3 d = q - p;
    const double u = d.dot((a - p).cross(b - p)), v = d.dot((b - p).cross(c - p)),
                 w = d.dot((c - p).cross(a - p));
    if ((u >= 0 && v >= 0 && w >= 0) || (u <= 0 && v <= 0 && w <= 0)) return 0;
  }
  double best = std::min((closest_point_on_triangle(p, a, b, c) - p).squaredNorm(),
                         (closest_point_on_triangle(q, a, b, c) - q).squaredNorm());
  const Vec3* corners[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Vec3& e0 = *corners[e];
    const Vec3& e1 = *corners[(e + 1) % 3];
    const auto [s, t] = closest_segment_parameters(p, q, e0, e1);
    best = std::min(best, (p + s * (q - p) - (e0 + t * (e1 - e0))).squaredNorm());
  }
  return best;
}

}  // namespace cagebench
