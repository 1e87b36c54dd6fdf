#include "cagebench/geometry/surface_queries.hpp"

#include "cagebench/base/error.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace cagebench {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;

namespace {
Point to_point(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}
}  // namespace

struct SurfaceQueries::Impl {
  Mesh mesh;
  std::unique_ptr<Tree> tree;
  std::unique_ptr<Side> side;
};

SurfaceQueries::SurfaceQueries(const SurfaceMesh& input) : impl_(std::make_unique<Impl>()) {
  if (input.vertices.empty() || input.faces.empty()) throw InputError("surface: empty mesh");
  Mesh& mesh = impl_->mesh;
  std::vector<Mesh::Vertex_index> index;
  index.reserve(input.vertices.size());
  for (const Vec3& v : input.vertices) index.push_back(mesh.add_vertex(to_point(v)));
  const int n = static_cast<int>(input.vertices.size());
  for (const auto& f : input.faces) {
    for (int k : f)
      if (k < 0 || k >= n)
        throw InputError("surface: face index " + std::to_string(k) + " out of range");
    if (mesh.add_face(index[f[0]], index[f[1]], index[f[2]]) == Mesh::null_face())
      throw InputError("surface: not a manifold triangle mesh");
  }
  impl_->tree = std::make_unique<Tree>(faces(mesh).first, faces(mesh).second, mesh);
  impl_->tree->build();
  impl_->tree->accelerate_distance_queries();
  impl_->side = std::make_unique<Side>(*impl_->tree);
}

SurfaceQueries::~SurfaceQueries() = default;
SurfaceQueries::SurfaceQueries(SurfaceQueries&&) noexcept = default;
SurfaceQueries& SurfaceQueries::operator=(SurfaceQueries&&) noexcept = default;

double SurfaceQueries::distance(const Vec3& p) const {
  return std::sqrt(impl_->tree->squared_distance(to_point(p)));
}

bool SurfaceQueries::inside(const Vec3& p) const {
  return (*impl_->side)(to_point(p)) != CGAL::ON_UNBOUNDED_SIDE;
}

namespace {

// Tree traversal deciding whether any triangle comes within the ball: boxes and triangles are
// tested in floating point with a relative margin, and only the undecided triangles with CGAL's
// exact ball-triangle predicate.
class BallTraversal {
 public:
  BallTraversal(const Mesh& mesh, const Point& centre, double radius)
      : mesh_(mesh), centre_(centre), sphere_(centre, radius * radius), r2_(radius * radius) {}

  bool go_further() const { return !hit_; }
  bool hit() const { return hit_; }

  template <class Primitive>
  void intersection(const Point&, const Primitive& primitive) {
    std::array<Point, 3> t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh_.halfedge(primitive.id()), mesh_))
      t[k++] = mesh_.point(v);
    const K::Triangle_3 triangle(t[0], t[1], t[2]);
    const double d2 = CGAL::squared_distance(centre_, triangle);
    if (d2 > r2_ * (1 + 1e-9)) return;
    if (d2 < r2_ * (1 - 1e-9) || CGAL::do_intersect(sphere_, triangle)) hit_ = true;
  }

  template <class Node>
  bool do_intersect(const Point&, const Node& node) const {
    const CGAL::Bbox_3& b = node.bbox();
    double d2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double c = centre_[i];
      const double gap = c < b.min(i) ? b.min(i) - c : c > b.max(i) ? c - b.max(i) : 0.0;
      d2 += gap * gap;
    }
    return d2 <= r2_ * (1 + 1e-9);
  }

 private:
  const Mesh& mesh_;
  Point centre_;
  K::Sphere_3 sphere_;
  double r2_;
  bool hit_ = false;
};

}  // namespace

bool SurfaceQueries::ball_is_clear(const Vec3& centre, double radius) const {
  if (!(radius >= 0)) return false;
  const Point c = to_point(centre);
  BallTraversal traversal(impl_->mesh, c, radius);
  impl_->tree->traversal(c, traversal);
  return !traversal.hit();
}

bool SurfaceQueries::segment_meets_surface(const Vec3& a, const Vec3& b) const {
  if (a == b)
    return impl_->tree->squared_distance(to_point(a)) == 0 &&
           (*impl_->side)(to_point(a)) == CGAL::ON_BOUNDARY;
  return impl_->tree->do_intersect(K::Segment_3(to_point(a), to_point(b)));
}

namespace {

double box_gap2(const CGAL::Bbox_3& a, const CGAL::Bbox_3& b) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, a.min(i) - b.max(i), b.min(i) - a.max(i)});
    d2 += gap * gap;
  }
  return d2;
}

// Closest-triangle search for a segment that meets no triangle: boxes nearer than the best
// distance so far are opened, nearest first; each triangle's distance is the least of its
// distances to the segment's ends and of the segment to its edges.
class SegmentDistanceTraversal {
 public:
  using Priority = double;
  SegmentDistanceTraversal(const Mesh& mesh, const Point& a, const Point& b, double best2)
      : mesh_(mesh), a_(a), b_(b), segment_(a, b), box_(a.bbox() + b.bbox()), best2_(best2) {}

  bool go_further() const { return true; }
  double best2() const { return best2_; }

  template <class Primitive>
  void intersection(const Point&, const Primitive& primitive) {
    std::array<Point, 3> t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh_.halfedge(primitive.id()), mesh_))
      t[k++] = mesh_.point(v);
    const CGAL::Bbox_3 tbox = t[0].bbox() + t[1].bbox() + t[2].bbox();
    if (box_gap2(box_, tbox) >= best2_) return;
    const K::Triangle_3 tri(t[0], t[1], t[2]);
    double d2 = std::min(CGAL::squared_distance(a_, tri), CGAL::squared_distance(b_, tri));
    for (int e = 0; e < 3 && d2 > 0; ++e)
      d2 = std::min(d2, CGAL::squared_distance(segment_, K::Segment_3(t[e], t[(e + 1) % 3])));
    best2_ = std::min(best2_, d2);
  }

  template <class Node>
  bool do_intersect(const Point&, const Node& node) const {
    return box_gap2(box_, node.bbox()) < best2_;
  }

  template <class Node>
  std::pair<bool, double> do_intersect_with_priority(const Point&, const Node& node) const {
    const double d2 = box_gap2(box_, node.bbox());
    return {d2 < best2_, -d2};
  }

 private:
  const Mesh& mesh_;
  Point a_, b_;
  K::Segment_3 segment_;
  CGAL::Bbox_3 box_;
  double best2_;
};

}  // namespace

double SurfaceQueries::segment_distance(const Vec3& a, const Vec3& b, double upper) const {
  if (segment_meets_surface(a, b)) return 0;
  if (a == b) return distance(a);
  const Point pa = to_point(a), pb = to_point(b);
  // Pad the hint so that rounding in the caller cannot make it smaller than the distance.
  const double start = std::isfinite(upper) ? upper * (1 + 1e-9) + 1e-300 : upper;
  SegmentDistanceTraversal traversal(impl_->mesh, pa, pb, start * start);
  impl_->tree->traversal_with_priority(pa, traversal);
  return std::sqrt(traversal.best2());
}

double polyline_surface_distance(const SurfaceQueries& surface, const Polyline& path) {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  if (path.size() == 1) return surface.distance(path.front());
  double best = std::numeric_limits<double>::infinity();
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    // The shared vertex bounds the next segment's distance: previous + previous length.
    const double hint = i == 0 ? previous : previous + (path[i] - path[i - 1]).norm();
    previous = surface.segment_distance(path[i], path[i + 1], hint);
    best = std::min(best, previous);
  }
  return best;
}

namespace {
bool piece_clear(const SurfaceQueries& surface, const Vec3& a, const Vec3& b, double t, int depth) {
  const double half = 0.5 * (b - a).norm();
  // Pad the radius against rounding of the midpoint and the half length.
  if (surface.ball_is_clear(0.5 * (a + b), (t + half) * (1 + 1e-12) + 1e-300)) return true;
  if (depth == 0) return false;
  const Vec3 m = 0.5 * (a + b);
  return piece_clear(surface, a, m, t, depth - 1) && piece_clear(surface, m, b, t, depth - 1);
}
}  // namespace

bool polyline_clear_of_surface(const SurfaceQueries& surface, const Polyline& path, double t,
                               int max_depth) {
  if (path.size() == 1) return surface.ball_is_clear(path.front(), t);
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!piece_clear(surface, path[i], path[i + 1], t, max_depth)) return false;
  return true;
}

}  // namespace cagebench
