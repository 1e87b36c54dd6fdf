#pragma once
// The closest points of two segments in space, in closed form.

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

}  // namespace cagebench
