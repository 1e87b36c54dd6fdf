#include "cagebench/geometry/linking.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/random.hpp"

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mpzf.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace cagebench {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;

// The vertices of a closed polyline without repeats.
Polyline closed_vertices(const Polyline& curve) {
  Polyline v;
  for (const Vec3& p : curve)
    if (v.empty() || v.back() != p) v.push_back(p);
  while (v.size() > 1 && v.back() == v.front()) v.pop_back();
  return v;
}

// Exact sign of det(a1 - a0, b1 - b0, c1 - c0) for double inputs. The floating-point value is
// trusted when it exceeds a bound on its rounding error (each difference is rounded once, the
// determinant then takes a few more roundings; 1e-14 is many times the worst case of about
// 10 * 2^-53 times the permanent); otherwise it is recomputed exactly with CGAL::Mpzf.
int sign_det(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, const Vec3& c0,
             const Vec3& c1) {
  const Vec3 a = a1 - a0, b = b1 - b0, c = c1 - c0;
  const double m0 = b.y() * c.z() - b.z() * c.y();
  const double m1 = b.x() * c.z() - b.z() * c.x();
  const double m2 = b.x() * c.y() - b.y() * c.x();
  const double det = a.x() * m0 - a.y() * m1 + a.z() * m2;
  const double perm = std::abs(a.x()) * (std::abs(b.y() * c.z()) + std::abs(b.z() * c.y())) +
                      std::abs(a.y()) * (std::abs(b.x() * c.z()) + std::abs(b.z() * c.x())) +
                      std::abs(a.z()) * (std::abs(b.x() * c.y()) + std::abs(b.y() * c.x()));
  if (perm > 1e-280) {
    const double bound = 1e-14 * perm;
    if (det > bound) return 1;
    if (det < -bound) return -1;
  }
  using M = CGAL::Mpzf;
  const auto diff = [](const Vec3& p, const Vec3& q) {
    return std::array<M, 3>{M(q.x()) - M(p.x()), M(q.y()) - M(p.y()), M(q.z()) - M(p.z())};
  };
  const auto ea = diff(a0, a1), eb = diff(b0, b1), ec = diff(c0, c1);
  const M exact = ea[0] * (eb[1] * ec[2] - eb[2] * ec[1]) -
                  ea[1] * (eb[0] * ec[2] - eb[2] * ec[0]) + ea[2] * (eb[0] * ec[1] - eb[1] * ec[0]);
  return static_cast<int>(CGAL::sign(exact));
}

// A deterministic sequence of projection directions: a fixed generic first choice, then
// pseudo-random unit vectors.
Vec3 direction(int attempt) {
  if (attempt == 0) return Vec3(0.2672612419124244, 0.5345224838248488, 0.8017837257372732);
  SplitMix64 engine(0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(attempt + 1));
  // Uniform in [-1, 1).
  auto next = [&engine]() { return uniform01(engine) * 2.0 - 1.0; };
  Vec3 w;
  do w = Vec3(next(), next(), next());
  while (w.norm() < 0.1 || w.norm() > 1.0);
  return w;
}

bool segments_meet(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const K::Point_3 a(p0.x(), p0.y(), p0.z()), b(p1.x(), p1.y(), p1.z());
  const K::Point_3 c(q0.x(), q0.y(), q0.z()), d(q1.x(), q1.y(), q1.z());
  if (a == b && c == d) return a == c;
  if (a == b) return K::Segment_3(c, d).has_on(a);
  if (c == d) return K::Segment_3(a, b).has_on(c);
  return CGAL::do_intersect(K::Segment_3(a, b), K::Segment_3(c, d));
}

enum class Outcome { Counted, Degenerate, Intersect };

struct Count {
  Outcome outcome = Outcome::Counted;
  int a_over = 0;  // sum of crossing signs where a passes over b
  int b_over = 0;  // the same where b passes over a
  std::size_t crossings = 0;
  Vec3 meeting = Vec3::Zero();
};

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;

std::vector<Box> projected_boxes(const Polyline& v, const Vec3& e1, const Vec3& e2, double pad) {
  std::vector<Box> boxes;
  boxes.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec3& p = v[i];
    const Vec3& q = v[(i + 1) % v.size()];
    const double pu = e1.dot(p), pv = e2.dot(p), qu = e1.dot(q), qv = e2.dot(q);
    boxes.emplace_back(CGAL::Bbox_2(std::min(pu, qu) - pad, std::min(pv, qv) - pad,
                                    std::max(pu, qu) + pad, std::max(pv, qv) + pad),
                       i);
  }
  return boxes;
}

// Counts the diagram of the projection along w. Crossing of a's segment P0P1 and b's Q0Q1 in the
// projection: Q0, Q1 on opposite sides of the plane through P0P1 containing w, and P0, P1 on
// opposite sides of the plane through Q0Q1 containing w. At such a crossing, b = a + t w with
// sign(t) = sign(det(A, B, Q0 - P0)) * sign(det(A, B, w)).
Count count_diagram(const Polyline& a, const Polyline& b, const Vec3& w, double pad) {
  Vec3 e1 = w.unitOrthogonal();
  Vec3 e2 = w.normalized().cross(e1);
  std::vector<Box> boxes_a = projected_boxes(a, e1, e2, pad);
  std::vector<Box> boxes_b = projected_boxes(b, e1, e2, pad);
  const Vec3 zero = Vec3::Zero();
  Count count;
  auto visit = [&](const Box& ba, const Box& bb) {
    if (count.outcome != Outcome::Counted) return;
    const std::size_t i = ba.info(), j = bb.info();
    const Vec3& p0 = a[i];
    const Vec3& p1 = a[(i + 1) % a.size()];
    const Vec3& q0 = b[j];
    const Vec3& q1 = b[(j + 1) % b.size()];
    const int o1 = sign_det(p0, p1, p0, q0, zero, w);
    const int o2 = sign_det(p0, p1, p0, q1, zero, w);
    if (o1 * o2 > 0) return;
    const int o3 = sign_det(q0, q1, q0, p0, zero, w);
    const int o4 = sign_det(q0, q1, q0, p1, zero, w);
    if (o3 * o4 > 0) return;
    if (o1 == 0 || o2 == 0 || o3 == 0 || o4 == 0) {
      if (segments_meet(p0, p1, q0, q1)) {
        count.outcome = Outcome::Intersect;
        count.meeting = p0;
      } else {
        count.outcome = Outcome::Degenerate;
      }
      return;
    }
    const int height = sign_det(p0, p1, q0, q1, p0, q0);
    if (height == 0) {  // a proper crossing of coplanar segments: they meet
      count.outcome = Outcome::Intersect;
      count.meeting = p0;
      return;
    }
    const int turn = sign_det(p0, p1, q0, q1, zero, w);
    ++count.crossings;
    if (height * turn > 0)
      count.b_over += turn;  // b above a: b = a + t w with t > 0
    else
      count.a_over += turn;
  };
  CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(), visit);
  return count;
}

}  // namespace

LinkingResult linking_number(const Polyline& curve_a, const Polyline& curve_b) {
  const Polyline a = closed_vertices(curve_a);
  const Polyline b = closed_vertices(curve_b);
  if (a.size() < 2 || b.size() < 2)
    throw InputError("linking number: each curve needs at least two distinct vertices");
  double scale = 0;
  for (const Polyline* c : {&a, &b})
    for (const Vec3& p : *c) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double pad = 1e-9 * std::max(scale, 1e-300);
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Vec3 w = direction(attempt);
    const Count count = count_diagram(a, b, w, pad);
    if (count.outcome == Outcome::Degenerate) continue;
    LinkingResult result;
    result.direction = w;
    if (count.outcome == Outcome::Intersect) {
      result.curves_intersect = true;
      result.meeting_point = count.meeting;
      return result;
    }
    // Over-crossings and under-crossings each give the linking number; they must agree.
    if (count.a_over != -count.b_over)
      throw std::logic_error("linking number: over- and under-crossing counts disagree");
    result.linking_number = count.a_over;
    result.crossings = count.crossings;
    return result;
  }
  throw std::runtime_error("linking number: no generic projection direction found in 64 tries");
}

namespace {

using Box3 = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;

std::vector<Box3> segment_boxes(const Polyline& v, std::size_t segments) {
  std::vector<Box3> boxes;
  boxes.reserve(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3& p = v[i];
    const Vec3& q = v[(i + 1) % v.size()];
    boxes.emplace_back(
        CGAL::Bbox_3(std::min(p.x(), q.x()), std::min(p.y(), q.y()), std::min(p.z(), q.z()),
                     std::max(p.x(), q.x()), std::max(p.y(), q.y()), std::max(p.z(), q.z())),
        i);
  }
  return boxes;
}

Point3 point3(const Vec3& v) {
  return Point3(v.x(), v.y(), v.z());
}

// Segments i and i+1 share vertex b (a -> b -> c): they may meet nowhere else.
bool adjacent_overlap(const Vec3& a, const Vec3& b, const Vec3& c) {
  const K::Segment_3 first(point3(a), point3(b)), second(point3(b), point3(c));
  return (a != b && second.has_on(point3(a))) || (c != b && first.has_on(point3(c))) ||
         (CGAL::collinear(point3(a), point3(b), point3(c)) &&
          !CGAL::collinear_are_ordered_along_line(point3(a), point3(b), point3(c)));
}

// Simplicity of the polyline with `segments` segments over vertices v (closed: wraps around).
bool is_simple(const Polyline& v, std::size_t segments, bool closed) {
  if (segments == 0) return true;
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    if (v[i] == v[i + 1]) return false;
  std::vector<Box3> boxes = segment_boxes(v, segments);
  const std::size_t n = segments;
  bool simple = true;
  auto visit = [&](const Box3& x, const Box3& y) {
    if (!simple) return;
    std::size_t i = x.info(), j = y.info();
    if (i > j) std::swap(i, j);
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % v.size()];
    const Vec3& c = v[j];
    const Vec3& d = v[(j + 1) % v.size()];
    if (j == i + 1) {
      if (adjacent_overlap(a, b, d)) simple = false;
    } else if (closed && i == 0 && j == n - 1) {
      if (n > 2 && adjacent_overlap(c, a, b)) simple = false;
      if (n == 2) simple = false;
    } else if (segments_meet(a, b, c, d)) {
      simple = false;
    }
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), visit);
  return simple;
}

}  // namespace

bool is_simple_closed(const Polyline& closed) {
  const Polyline v = closed_vertices(closed);
  if (v.size() < 3) return false;
  return is_simple(v, v.size(), true);
}

bool is_simple_path(const Polyline& input) {
  Polyline path;  // consecutive repeated points are one point of the path
  for (const Vec3& p : input)
    if (path.empty() || path.back() != p) path.push_back(p);
  if (path.size() < 2) return !path.empty();
  if (path.size() > 2 && path.front() == path.back()) return false;
  return is_simple(path, path.size() - 1, false);
}

bool polylines_meet(const Polyline& a, const Polyline& b) {
  if (a.empty() || b.empty()) return false;
  const Polyline pa = a.size() == 1 ? Polyline{a[0], a[0]} : a;
  const Polyline pb = b.size() == 1 ? Polyline{b[0], b[0]} : b;
  std::vector<Box3> boxes_a = segment_boxes(pa, pa.size() - 1);
  std::vector<Box3> boxes_b = segment_boxes(pb, pb.size() - 1);
  bool meet = false;
  auto visit = [&](const Box3& x, const Box3& y) {
    if (!meet && segments_meet(pa[x.info()], pa[x.info() + 1], pb[y.info()], pb[y.info() + 1]))
      meet = true;
  };
  CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(), visit);
  return meet;
}

}  // namespace cagebench
