#include "cagebench/certificate/loop_hull.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Mpzf.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Projection_traits_xz_3.h>
#include <CGAL/Projection_traits_yz_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace cagebench {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

namespace {

Point to_point(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}
Vec3 to_vec(const Point& p) {
  return Vec3(p.x(), p.y(), p.z());
}

// The 2D convex hull, counter-clockwise in the projection that drops coordinate `axis`.
template <class Traits>
std::vector<Point> hull_2(const std::vector<Point>& points) {
  std::vector<Point> out;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(out), Traits());
  return out;
}

}  // namespace

struct LoopHull::Impl {
  int dimension = 3;
  std::vector<Point> corners;  // hull corners (exact)
  std::vector<Vec3> vertices;  // the same as Vec3
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::pair<int, int>> edges;  // the polytope's edges (3D) or polygon edges (2D)
  std::vector<CGAL::Bbox_3> triangle_boxes;
  CGAL::Bbox_3 box;
  // Flat hull: three corners spanning the plane, and the coordinate dropped by the projection.
  Point plane_a, plane_b, plane_c;
  int drop_axis = 2;
  // Bounding planes (unit outward normal n, offset o: n.x - o <= 0 inside), floating point.
  std::vector<Vec3> normals;
  std::vector<double> offsets;
  // In-plane frame of a flat hull.
  Vec3 origin = Vec3::Zero(), e1 = Vec3::UnitX(), e2 = Vec3::UnitY();

  K::Point_2 project(const Point& p) const {
    if (drop_axis == 2) return K::Point_2(p.x(), p.y());
    if (drop_axis == 1) return K::Point_2(p.x(), p.z());
    return K::Point_2(p.y(), p.z());
  }

  bool contains(const Point& p) const {
    if (dimension == 3) {
      for (const auto& t : triangles)
        if (CGAL::orientation(corners[t[0]], corners[t[1]], corners[t[2]], p) == CGAL::POSITIVE)
          return false;
      return true;
    }
    if (!CGAL::coplanar(plane_a, plane_b, plane_c, p)) return false;
    // The convex polygon is counter-clockwise in the projection: q lies in the fan triangle
    // (corner 0, corner lo, corner lo + 1) whose wedge at corner 0 holds it, found by bisection
    // (log n exact orientation tests), and inside it unless right of its outer edge.
    const K::Point_2 q = project(p);
    const std::size_t n = corners.size();
    const K::Point_2 o = project(corners[0]);
    if (CGAL::orientation(o, project(corners[1]), q) == CGAL::RIGHT_TURN ||
        CGAL::orientation(o, project(corners[n - 1]), q) == CGAL::LEFT_TURN)
      return false;
    std::size_t lo = 1, hi = n - 1;  // q is not right of o -> lo and not left of o -> hi
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (CGAL::orientation(o, project(corners[mid]), q) == CGAL::RIGHT_TURN)
        hi = mid;
      else
        lo = mid;
    }
    return CGAL::orientation(project(corners[lo]), project(corners[hi]), q) != CGAL::RIGHT_TURN;
  }

  bool meets_segment(const Point& a, const Point& b) const {
    if (contains(a) || contains(b)) return true;
    if (a == b) return false;
    const CGAL::Bbox_3 sbox = a.bbox() + b.bbox();
    if (!CGAL::do_overlap(sbox, box)) return false;
    if (dimension == 2) {
      const auto oa = CGAL::orientation(plane_a, plane_b, plane_c, a);
      const auto ob = CGAL::orientation(plane_a, plane_b, plane_c, b);
      if (oa == ob && oa != CGAL::COPLANAR) return false;
    }
    // Both ends outside: the segment meets the closed solid only through its boundary; a flat
    // hull is the union of its triangles.
    const K::Segment_3 s(a, b);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      if (!CGAL::do_overlap(sbox, triangle_boxes[i])) continue;
      const auto& t = triangles[i];
      if (CGAL::do_intersect(s, K::Triangle_3(corners[t[0]], corners[t[1]], corners[t[2]])))
        return true;
    }
    return false;
  }
};

LoopHull::LoopHull(const Polyline& input) : impl_(std::make_unique<Impl>()) {
  Impl& h = *impl_;
  std::vector<Point> points;
  points.reserve(input.size());
  for (const Vec3& p : input) points.push_back(to_point(p));
  // Find three corners spanning a plane and a fourth off it (exact predicates).
  std::size_t i1 = 0, i2 = 0, i3 = 0;
  for (std::size_t i = 1; i < points.size() && !i1; ++i)
    if (points[i] != points[0]) i1 = i;
  for (std::size_t i = 1; i < points.size() && i1 && !i2; ++i)
    if (!CGAL::collinear(points[0], points[i1], points[i])) i2 = i;
  if (!i2) throw InputError("loop: its points do not span a plane (collinear or fewer than three)");
  for (std::size_t i = 1; i < points.size() && !i3; ++i)
    if (!CGAL::coplanar(points[0], points[i1], points[i2], points[i])) i3 = i;
  h.dimension = i3 ? 3 : 2;

  if (h.dimension == 3) {
    CGAL::Surface_mesh<Point> mesh;
    CGAL::convex_hull_3(points.begin(), points.end(), mesh);
    std::map<CGAL::Surface_mesh<Point>::Vertex_index, int> index;
    const SurfaceMesh hull = from_cgal(mesh, "convex hull", &index);
    // The polytope's own edges: an edge between two coplanar triangles is a diagonal that CGAL
    // drew across a flat facet, and which diagonal it draws depends on the run.
    std::vector<std::pair<int, int>> edges;
    for (auto e : mesh.edges()) {
      const auto he = mesh.halfedge(e);
      const auto across = mesh.opposite(he);
      if (CGAL::coplanar(mesh.point(mesh.source(he)), mesh.point(mesh.target(he)),
                         mesh.point(mesh.target(mesh.next(he))),
                         mesh.point(mesh.target(mesh.next(across)))))
        continue;
      edges.emplace_back(index[mesh.source(he)], index[mesh.target(he)]);
    }
    // CGAL's hull lists its faces in an order that depends on memory addresses (it walks a map
    // keyed by vertex handles): corners, faces and edges in a canonical order make every later
    // construction on the hull independent of the run.
    std::vector<int> by_position(hull.vertices.size());
    std::iota(by_position.begin(), by_position.end(), 0);
    std::sort(by_position.begin(), by_position.end(), [&](int a, int b) {
      const Vec3 &p = hull.vertices[a], &q = hull.vertices[b];
      return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
    });
    std::vector<int> rank(hull.vertices.size());
    for (std::size_t r = 0; r < by_position.size(); ++r) rank[by_position[r]] = static_cast<int>(r);
    for (int v : by_position) {
      const Vec3& c = hull.vertices[v];
      h.corners.emplace_back(c.x(), c.y(), c.z());
    }
    for (const auto& f : hull.faces) {
      std::array<int, 3> t{rank[f[0]], rank[f[1]], rank[f[2]]};
      // The smallest corner first, the orientation kept.
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      h.triangles.push_back(t);
    }
    std::sort(h.triangles.begin(), h.triangles.end());
    for (const auto& [a, b] : edges)
      h.edges.emplace_back(std::min(rank[a], rank[b]), std::max(rank[a], rank[b]));
    std::sort(h.edges.begin(), h.edges.end());
    // Outward orientation: every corner lies on the non-positive side of every face.
    const auto& t0 = h.triangles.front();
    for (const Point& c : h.corners)
      if (CGAL::orientation(h.corners[t0[0]], h.corners[t0[1]], h.corners[t0[2]], c) ==
          CGAL::POSITIVE)
        throw std::logic_error("convex hull: faces are not oriented outward");
    for (const auto& t : h.triangles) {
      const Vec3 a = to_vec(h.corners[t[0]]), b = to_vec(h.corners[t[1]]),
                 c = to_vec(h.corners[t[2]]);
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() == 0)
        continue;  // a sliver too thin for a floating-point plane: the others bound
      n.normalize();
      h.normals.push_back(n);
      h.offsets.push_back(std::max({n.dot(a), n.dot(b), n.dot(c)}));
    }
  } else {
    h.plane_a = points[0];
    h.plane_b = points[i1];
    h.plane_c = points[i2];
    // A coordinate projection in which the plane does not collapse (exact test).
    for (int axis : {2, 1, 0}) {
      h.drop_axis = axis;
      if (!CGAL::collinear(h.project(h.plane_a), h.project(h.plane_b), h.project(h.plane_c))) break;
    }
    if (h.drop_axis == 2)
      h.corners = hull_2<CGAL::Projection_traits_xy_3<K>>(points);
    else if (h.drop_axis == 1)
      h.corners = hull_2<CGAL::Projection_traits_xz_3<K>>(points);
    else
      h.corners = hull_2<CGAL::Projection_traits_yz_3<K>>(points);
    const int n = static_cast<int>(h.corners.size());
    // Make the polygon counter-clockwise in the projection (orientation test on a corner triple).
    if (n >= 3 && CGAL::orientation(h.project(h.corners[0]), h.project(h.corners[1]),
                                    h.project(h.corners[2])) == CGAL::RIGHT_TURN)
      std::reverse(h.corners.begin(), h.corners.end());
    for (int i = 1; i + 1 < n; ++i) h.triangles.push_back({0, i, i + 1});
    for (int i = 0; i < n; ++i) h.edges.emplace_back(i, (i + 1) % n);
    const Vec3 a = to_vec(h.plane_a), b = to_vec(h.plane_b), c = to_vec(h.plane_c);
    const Vec3 normal = (b - a).cross(c - a).normalized();
    h.origin = a;
    h.e1 = (b - a).normalized();
    h.e2 = normal.cross(h.e1).normalized();
    for (int i = 0; i < n; ++i) {
      const Vec3 p = to_vec(h.corners[i]), q = to_vec(h.corners[(i + 1) % n]);
      // Outward in-plane normal of edge pq of a polygon that is counter-clockwise about `normal`
      // or clockwise: pick the side away from the other corners.
      Vec3 out = (q - p).cross(normal).normalized();
      const Vec3 other = to_vec(h.corners[(i + 2) % n]);
      if (out.dot(other - p) > 0) out = -out;
      h.normals.push_back(out);
      h.offsets.push_back(std::max(out.dot(p), out.dot(q)));
    }
  }
  for (const Point& c : h.corners) h.vertices.push_back(to_vec(c));
  h.box = h.corners.front().bbox();
  for (const Point& c : h.corners) h.box += c.bbox();
  for (const auto& t : h.triangles)
    h.triangle_boxes.push_back(h.corners[t[0]].bbox() + h.corners[t[1]].bbox() +
                               h.corners[t[2]].bbox());
}

LoopHull::~LoopHull() = default;
LoopHull::LoopHull(LoopHull&&) noexcept = default;
LoopHull& LoopHull::operator=(LoopHull&&) noexcept = default;

int LoopHull::dimension() const {
  return impl_->dimension;
}
const std::vector<Vec3>& LoopHull::vertices() const {
  return impl_->vertices;
}
const std::vector<std::array<int, 3>>& LoopHull::triangles() const {
  return impl_->triangles;
}
bool LoopHull::contains(const Vec3& p) const {
  return impl_->contains(to_point(p));
}

bool LoopHull::meets_segment(const Vec3& a, const Vec3& b) const {
  return impl_->meets_segment(to_point(a), to_point(b));
}

bool LoopHull::meets_polyline(const Polyline& path) const {
  if (path.size() == 1) return contains(path.front());
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (meets_segment(path[i], path[i + 1])) return true;
  return false;
}

namespace {

// The largest squared distance between two of `points`, the same value as comparing every pair,
// in about O(n log n) for points in convex position: a median-split tree of boxes, and a branch
// and bound over pairs of its nodes that drops a pair whose boxes cannot hold a farther pair.
class FarthestPair {
 public:
  explicit FarthestPair(const std::vector<Vec3>& points) : points_(points) {
    order_.resize(points.size());
    std::iota(order_.begin(), order_.end(), 0);
    if (!points.empty()) build(0, points.size());
  }

  double squared_diameter() {
    if (points_.size() < 2) return 0;
    // A good first pair: two sweeps to the farthest point from the last one.
    std::size_t from = 0;
    for (int sweep = 0; sweep < 3; ++sweep) {
      std::size_t to = from;
      for (std::size_t i = 0; i < points_.size(); ++i) {
        const double d = (points_[i] - points_[from]).squaredNorm();
        if (d > best_) best_ = d, to = i;
      }
      from = to;
    }
    search(0, 0);
    return best_;
  }

 private:
  struct Node {
    Vec3 lo, hi;
    std::size_t begin, end;  // range in order_
    int left = -1, right = -1;
  };
  static constexpr std::size_t kLeaf = 8;

  int build(std::size_t begin, std::size_t end) {
    Node node{Vec3::Constant(std::numeric_limits<double>::infinity()),
              Vec3::Constant(-std::numeric_limits<double>::infinity()), begin, end};
    for (std::size_t i = begin; i < end; ++i) {
      node.lo = node.lo.cwiseMin(points_[order_[i]]);
      node.hi = node.hi.cwiseMax(points_[order_[i]]);
    }
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    if (end - begin > kLeaf) {
      int axis = 0;
      (node.hi - node.lo).maxCoeff(&axis);
      const std::size_t middle = begin + (end - begin) / 2;
      std::nth_element(
          order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
          [&](std::size_t a, std::size_t b) { return points_[a][axis] < points_[b][axis]; });
      const int left = build(begin, middle);
      const int right = build(middle, end);
      nodes_[index].left = left;
      nodes_[index].right = right;
    }
    return index;
  }

  // An upper bound on the squared distance of a point of box a to a point of box b, raised
  // above the rounding of any pair's computed squared distance.
  double bound(const Node& a, const Node& b) const {
    const Vec3 span = (a.hi - b.lo).cwiseAbs().cwiseMax((b.hi - a.lo).cwiseAbs());
    return span.squaredNorm() * (1 + 1e-12);
  }

  void search(int a, int b) {
    const Node& x = nodes_[a];
    const Node& y = nodes_[b];
    if (bound(x, y) <= best_) return;
    if (x.left < 0 && y.left < 0) {
      for (std::size_t i = x.begin; i < x.end; ++i)
        for (std::size_t j = a == b ? i + 1 : y.begin; j < y.end; ++j)
          best_ = std::max(best_, (points_[order_[i]] - points_[order_[j]]).squaredNorm());
      return;
    }
    if (a == b) {
      search(x.left, x.left);
      search(x.right, x.right);
      search(x.left, x.right);
      return;
    }
    // Split the larger node, the nearer-looking half of the other pair first.
    const bool split_x = y.left < 0 || (x.left >= 0 && x.end - x.begin >= y.end - y.begin);
    const int keep = split_x ? b : a;
    const int first = split_x ? x.left : y.left, second = split_x ? x.right : y.right;
    const bool swap = bound(nodes_[second], nodes_[keep]) > bound(nodes_[first], nodes_[keep]);
    search(swap ? second : first, keep);
    search(swap ? first : second, keep);
  }

  const std::vector<Vec3>& points_;
  std::vector<std::size_t> order_;
  std::vector<Node> nodes_;
  double best_ = 0;
};

// Exact sign of the 2D cross product of (p1 - p0) and (q1 - q0) in coordinates (u, w) of
// double inputs: the floating-point value when it exceeds a bound on its rounding error (each
// difference rounded once, then two products and a difference; 1e-14 is many times the worst
// case), otherwise recomputed exactly with CGAL::Mpzf.
int sign_cross(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, int u, int w) {
  const double a = p1[u] - p0[u], b = p1[w] - p0[w], c = q1[u] - q0[u], d = q1[w] - q0[w];
  const double cross = a * d - b * c;
  const double magnitude = std::abs(a * d) + std::abs(b * c);
  if (magnitude > 1e-280) {
    if (cross > 1e-14 * magnitude) return 1;
    if (cross < -1e-14 * magnitude) return -1;
  }
  using M = CGAL::Mpzf;
  const M exact =
      (M(p1[u]) - M(p0[u])) * (M(q1[w]) - M(q0[w])) - (M(p1[w]) - M(p0[w])) * (M(q1[u]) - M(q0[u]));
  return static_cast<int>(CGAL::sign(exact));
}

// The largest squared distance between two corners of a convex polygon (corners in order,
// no three collinear, all in one plane), the same value as comparing every pair: the farthest
// pair is antipodal (it has parallel supporting lines), and rotating calipers list every
// antipodal pair in O(h). Antipodality is affine, so it is decided exactly in the coordinates
// (u, w) of a projection in which the polygon does not collapse.
double polygon_squared_diameter(const std::vector<Vec3>& p, int u, int w) {
  const std::size_t n = p.size();
  double best = 0;
  const auto consider = [&](std::size_t a, std::size_t b) {
    best = std::max(best, (p[a % n] - p[b % n]).squaredNorm());
  };
  // The sign of the turn from edge i to edge j is the same for counter-clockwise and clockwise
  // polygons once multiplied by the polygon's own orientation.
  const int orientation = sign_cross(p[0], p[1], p[1], p[2], u, w);
  std::size_t j = 1;
  for (std::size_t i = 0; i < n; ++i) {
    // Advance j while edge j still moves away from edge i's line (at most 3n steps in all).
    int turn = 0;
    for (std::size_t steps = 0; steps < 2 * n; ++steps) {
      turn = orientation * sign_cross(p[i], p[(i + 1) % n], p[j % n], p[(j + 1) % n], u, w);
      if (turn <= 0) break;
      ++j;
    }
    consider(i, j);
    consider(i + 1, j);
    if (turn == 0) {  // edge j parallel to edge i: its other end is antipodal too
      consider(i, j + 1);
      consider(i + 1, j + 1);
    }
  }
  return best;
}

}  // namespace

double LoopHull::diameter() const {
  const Impl& h = *impl_;
  if (h.dimension == 2 && h.vertices.size() >= 3) {
    const int u = h.drop_axis == 0 ? 1 : 0, w = h.drop_axis == 2 ? 1 : 2;
    return std::sqrt(polygon_squared_diameter(h.vertices, u, w));
  }
  return std::sqrt(FarthestPair(h.vertices).squared_diameter());
}

Vec3 LoopHull::centroid() const {
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : impl_->vertices) c += v;
  return c / static_cast<double>(impl_->vertices.size());
}

double LoopHull::distance_lower_bound(const Vec3& p) const {
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < impl_->normals.size(); ++i)
    best = std::max(best, impl_->normals[i].dot(p) - impl_->offsets[i]);
  return best;
}

std::optional<Polyline> LoopHull::scaled_hull_augmentation(const Vec3& u, const Vec3& v) const {
  if (contains(u) || contains(v)) return std::nullopt;
  const Vec3 c = centroid();
  std::vector<Vec3> m;
  for (const Vec3& x : impl_->vertices) m.push_back(c + 2.0 * (x - c));
  const auto closest = [&m](const Vec3& p) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < m.size(); ++i)
      if ((m[i] - p).squaredNorm() < (m[best] - p).squaredNorm()) best = i;
    return best;
  };
  const std::size_t us = closest(u), vs = closest(v);
  std::vector<std::vector<int>> adjacent(m.size());
  for (const auto& [a, b] : impl_->edges) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<int> parent(m.size(), -1);
  std::queue<int> queue;
  parent[us] = static_cast<int>(us);
  queue.push(static_cast<int>(us));
  while (!queue.empty()) {
    const int x = queue.front();
    queue.pop();
    for (int y : adjacent[x])
      if (parent[y] < 0) {
        parent[y] = x;
        queue.push(y);
      }
  }
  if (parent[vs] < 0) return std::nullopt;
  Polyline walk;  // from v' back to u'
  for (int x = static_cast<int>(vs);; x = parent[x]) {
    walk.push_back(m[x]);
    if (x == static_cast<int>(us)) break;
  }
  Polyline path{u};
  path.insert(path.end(), walk.rbegin(), walk.rend());
  path.push_back(v);
  if (meets_polyline(path)) return std::nullopt;
  return path;
}

std::optional<Polyline> LoopHull::radial_augmentation(const Vec3& u, const Vec3& v) const {
  if (contains(u) || contains(v)) return std::nullopt;
  const Vec3 c = centroid();
  double r_max = 0;
  for (const Vec3& x : impl_->vertices) r_max = std::max(r_max, (x - c).norm());
  const Vec3 du = (u - c).normalized(), dv = (v - c).normalized();
  const double radius = std::max((u - c).norm(), (v - c).norm()) + 3.0 * r_max;
  Polyline path{u, c + radius * du};
  // Great circle from du to dv in steps of at most 30 degrees: each chord stays at least
  // radius * cos(15 deg) > r_max from the centroid, outside the hull.
  Vec3 axis = du.cross(dv);
  double angle = std::atan2(axis.norm(), du.dot(dv));
  if (axis.norm() < 1e-9)
    axis = du.unitOrthogonal();  // equal or opposite directions
  else
    axis.normalize();
  if (du.dot(dv) < 0 && angle < 1e-6) angle = M_PI;
  const int steps = static_cast<int>(std::ceil(angle / (M_PI / 6)));
  for (int k = 1; k <= steps; ++k) {
    const double t = angle * k / steps;
    const Vec3 d =
        du * std::cos(t) + axis.cross(du) * std::sin(t) + axis * axis.dot(du) * (1 - std::cos(t));
    path.push_back(c + radius * d);
  }
  path.push_back(v);
  if (meets_polyline(path)) return std::nullopt;
  return path;
}

namespace {

// The convex hull of 2D points, counter-clockwise (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convex_polygon(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

ReachBound LoopHull::reach_bound(const std::vector<Segment>& gamma, double tolerance,
                                 double decide) const {
  if (gamma.empty()) throw std::invalid_argument("reach_bound: no tool segments");
  const Impl& h = *impl_;
  // A 3D hull thinner than `thin` (rounding off a flat loop, as two coplanar hands give) is
  // refined with squares in its mean plane: every point of S(l) is within `thickness` of its
  // projection, which lies in the projected hull, so a square is pruned only when its centre is
  // farther than half-diagonal + thickness from S(l), and the bound grows by the thickness
  // (dist(., Gamma) is 1-Lipschitz).
  Vec3 origin = h.origin, e1 = h.e1, e2 = h.e2;
  double thickness = 0;
  int dim = h.dimension;
  if (dim == 3) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& x : h.vertices) centre += x;
    centre /= static_cast<double>(h.vertices.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    double size = 0;
    for (const Vec3& x : h.vertices) {
      scatter += (x - centre) * (x - centre).transpose();
      size = std::max(size, (x - centre).norm());
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
    const Vec3 normal = solver.eigenvectors().col(0).normalized();
    for (const Vec3& x : h.vertices)
      thickness = std::max(thickness, std::abs((x - centre).dot(normal)));
    if (thickness <= 1e-7 * size) {
      dim = 2;
      origin = centre;
      e1 = solver.eigenvectors().col(2).normalized();
      e2 = normal.cross(e1).normalized();
    } else {
      thickness = 0;
    }
  }
  // The projected hull (counter-clockwise) when refining a thin hull in its plane.
  std::vector<Eigen::Vector2d> projected_hull;
  if (thickness > 0) {
    std::vector<Eigen::Vector2d> q;
    for (const Vec3& x : h.vertices) q.emplace_back((x - origin).dot(e1), (x - origin).dot(e2));
    projected_hull = convex_polygon(q);
  }
  // Outward unit normals and offsets of the projected hull's edges.
  std::vector<Eigen::Vector2d> edge_normals;
  std::vector<double> edge_offsets;
  for (std::size_t i = 0; i < projected_hull.size(); ++i) {
    const Eigen::Vector2d a = projected_hull[i],
                          b = projected_hull[(i + 1) % projected_hull.size()];
    const Eigen::Vector2d n = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
    edge_normals.push_back(n);
    edge_offsets.push_back(n.dot(a));
  }
  // A lower bound on the distance from a cell centre to S(l) (3D), or to the projected hull.
  const auto outside_of = [&](const Vec3& centre, const Vec3& p) {
    if (thickness == 0) return distance_lower_bound(p);
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < edge_normals.size(); ++i)
      best = std::max(
          best, edge_normals[i].dot(Eigen::Vector2d(centre.x(), centre.y())) - edge_offsets[i]);
    return best;
  };
  // Cells in frame coordinates: 3D uses the world axes, a flat hull its in-plane frame.
  const auto world = [&](const Vec3& q) -> Vec3 {
    return dim == 3 ? q : Vec3(origin + q.x() * e1 + q.y() * e2);
  };
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& x : h.vertices) {
    const Vec3 q = dim == 3 ? x : Vec3((x - origin).dot(e1), (x - origin).dot(e2), 0.0);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  double half = 0.5 * (hi - lo).maxCoeff();
  half *= 1 + 1e-9;
  const double diag_factor = std::sqrt(static_cast<double>(dim));
  // Slack for floating-point rounding in frames, planes and distances (relative to the size).
  const double slack = 1e-9 * std::max(half, 1e-300);
  struct Cell {
    Vec3 centre;             // frame coordinates
    double half;             // half side
    double bound;            // dist(centre) + half-diagonal
    std::size_t first, end;  // its range in `candidates`: the segments that can be nearest in it
  };
  auto worse = [](const Cell& a, const Cell& b) { return a.bound < b.bound; };
  std::priority_queue<Cell, std::vector<Cell>, decltype(worse)> queue(worse);
  // For a point x of a cell with centre c and half-diagonal r, the nearest segment s* has
  // d(c, s*) <= d(x, s*) + r <= d(c) + 2r: only those segments are kept for its sub-cells.
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t i = 0; i < gamma.size(); ++i) candidates.push_back(i);
  ReachBound result;
  result.lower = -1;
  std::size_t evaluations = 0;
  std::vector<double> distances;
  auto visit = [&](const Vec3& centre, double cell_half, std::size_t first, std::size_t end) {
    const Vec3 p = world(centre);
    const double r = cell_half * diag_factor;
    evaluations += thickness == 0 ? h.normals.size() : edge_normals.size();
    const double outside = outside_of(centre, p);
    if (outside > r + slack) return;  // the cell cannot meet S(l) (or its projection)
    evaluations += end - first;
    distances.clear();
    double dist = std::numeric_limits<double>::infinity();
    for (std::size_t k = first; k < end; ++k) {
      distances.push_back(point_segment_distance(p, gamma[candidates[k]]));
      dist = std::min(dist, distances.back());
    }
    ++result.samples;
    // A centre in the projected hull is within `thickness` of a point of S(l).
    const double attained = outside > 0 ? -1 : dist - thickness;
    if (attained > result.lower) {
      result.lower = attained;
      result.farthest = p;
    }
    const double keep = dist + 2 * r + slack;
    std::size_t count = 0;
    for (double distance : distances) count += distance <= keep ? 1 : 0;
    if (count == end - first) {  // nothing pruned: the sub-cells share the parent's range
      queue.push({centre, cell_half, dist + r, first, end});
      return;
    }
    const std::size_t kept = candidates.size();
    for (std::size_t k = first; k < end; ++k)
      if (distances[k - first] <= keep) candidates.push_back(candidates[k]);
    queue.push({centre, cell_half, dist + r, kept, candidates.size()});
  };
  Vec3 start = 0.5 * (lo + hi);
  if (dim == 2) start.z() = 0;
  visit(start, half, 0, gamma.size());
  // Corners always lie in S(l): they seed the lower bound (every corner, or evenly spread ones
  // when corners times segments pass 1e8, so that seeding stays bounded too).
  const std::size_t stride = std::max<std::size_t>(1, h.vertices.size() * gamma.size() / 100000000);
  for (std::size_t i = 0; i < h.vertices.size(); i += stride) {
    const Vec3& x = h.vertices[i];
    const double dist = distance_to_segments(x, gamma);
    if (dist > result.lower) {
      result.lower = dist;
      result.farthest = x;
    }
  }
  const double tol = std::max(tolerance, 1e-12 * half);
  // The bound stays sound if refinement stops early: at most this many cells, and this many
  // distance and plane evaluations, so that a loop of any length ends.
  constexpr std::size_t kMaxSamples = 500000;
  constexpr std::size_t kMaxEvaluations = 1000000000;
  while (!queue.empty() && result.samples < kMaxSamples && evaluations < kMaxEvaluations) {
    const Cell cell = queue.top();
    // In a thin hull the upper bound exceeds a cell's by the thickness and the lower bound is
    // the distance less the thickness.
    if (cell.bound <= result.lower + tol + 2 * thickness) break;
    if (decide > 0 && (cell.bound + thickness + slack < decide || result.lower >= decide)) break;
    queue.pop();
    const double child = 0.5 * cell.half;
    const int children = dim == 3 ? 8 : 4;
    for (int k = 0; k < children; ++k) {
      Vec3 offset((k & 1) ? child : -child, (k & 2) ? child : -child, (k & 4) ? child : -child);
      if (dim == 2) offset.z() = 0;
      visit(cell.centre + offset, child, cell.first, cell.end);
    }
  }
  const double top = queue.empty() ? result.lower : queue.top().bound;
  result.upper = std::max(top, result.lower) + thickness + slack;
  return result;
}

}  // namespace cagebench
