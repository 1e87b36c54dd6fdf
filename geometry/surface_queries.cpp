#include "cagebench/geometry/surface_queries.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"
#include "cagebench/geometry/triangle_bvh.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/squared_distance_3.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;

Point to_point(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}

}  // namespace

// Distances and nearest points come from a TriangleBvh (nearest box first, exact pruning, a
// closed-form point-triangle projection): the same values as CGAL's AABB-tree distance up to
// rounding, several times faster, and need no connectivity. A CGAL AABB tree over the surface as a
// CGAL mesh serves the exact side test and the ball and segment queries. Each is built on its
// first use, so that a user of only one kind of query pays for one structure.
struct SurfaceQueries::Impl {
  explicit Impl(const SurfaceMesh& surface) : surface(surface) {}

  // The flags spare the queries the cost of std::call_once once a structure is built.
  const TriangleBvh& bvh() const {
    if (!bvh_ready.load(std::memory_order_acquire))
      std::call_once(bvh_built, [this] {
        bvh_tree.emplace(surface);
        bvh_ready.store(true, std::memory_order_release);
      });
    return *bvh_tree;
  }

  struct CgalQueries {
    Mesh mesh;
    std::optional<Tree> tree;
    std::optional<Side> side;
  };
  // Throws InputError when the surface is not a manifold triangle mesh.
  const CgalQueries& cgal() const {
    if (cgal_ready.load(std::memory_order_acquire)) return cgal_queries;
    std::call_once(cgal_built, [this] {
      CgalQueries& q = cgal_queries;
      std::size_t rejected = 0;
      q.mesh = to_cgal<Mesh>(surface, &rejected);
      if (rejected > 0) throw InputError("surface: not a manifold triangle mesh");
      q.tree.emplace(faces(q.mesh).first, faces(q.mesh).second, q.mesh);
      q.tree->build();
      q.side.emplace(*q.tree);
      cgal_ready.store(true, std::memory_order_release);
    });
    return cgal_queries;
  }

  SurfaceMesh surface;
  mutable std::atomic<bool> bvh_ready{false};
  mutable std::once_flag bvh_built;
  mutable std::optional<TriangleBvh> bvh_tree;
  mutable std::atomic<bool> cgal_ready{false};
  mutable std::once_flag cgal_built;
  mutable CgalQueries cgal_queries;
};

SurfaceQueries::SurfaceQueries(const SurfaceMesh& surface) {
  if (surface.vertices.empty() || surface.faces.empty())
    throw InputError("surface: empty mesh (no vertices or no faces)");
  const int n = static_cast<int>(surface.vertices.size());
  for (const auto& f : surface.faces)
    for (int k : f)
      if (k < 0 || k >= n)
        throw InputError("surface: face index " + std::to_string(k) + " out of range");
  impl_ = std::make_unique<Impl>(surface);
}

SurfaceQueries::~SurfaceQueries() = default;
SurfaceQueries::SurfaceQueries(SurfaceQueries&&) noexcept = default;
SurfaceQueries& SurfaceQueries::operator=(SurfaceQueries&&) noexcept = default;

const TriangleBvh& SurfaceQueries::bvh() const {
  return impl_->bvh();
}

double SurfaceQueries::distance(const Vec3& p) const {
  return std::sqrt(impl_->bvh().nearest(p).squared_distance);
}

Vec3 SurfaceQueries::closest_point(const Vec3& p) const {
  return impl_->bvh().nearest(p).point;
}

SurfaceQueries::Nearest SurfaceQueries::nearest(const Vec3& p, int hint_triangle) const {
  const TriangleBvh::Nearest n = impl_->bvh().nearest(p, hint_triangle);
  return {n.point, std::sqrt(n.squared_distance), n.triangle};
}

std::vector<double> SurfaceQueries::distances(const std::vector<Vec3>& points) const {
  impl_->bvh();  // built before the threads start
  std::vector<double> result(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        result[i] = distance(points[i]);
                    });
  return result;
}

double SurfaceQueries::min_distance_along(const Vec3& a, const Vec3& b) const {
  return impl_->bvh().segment_distance(a, b);
}

namespace {

// The least of segment_distance(a, b, upper) over the segments of `path` (at least two points),
// each asked with an upper bound: the previous segment's distance plus its length (the distance
// is 1-Lipschitz and the segments share a vertex).
template <class SegmentDistance>
double least_over_segments(const Polyline& path, SegmentDistance&& segment_distance) {
  double best = std::numeric_limits<double>::infinity();
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double hint = i == 0 ? previous : previous + (path[i] - path[i - 1]).norm();
    previous = segment_distance(path[i], path[i + 1], hint);
    best = std::min(best, previous);
  }
  return best;
}

}  // namespace

double SurfaceQueries::min_distance_along(const Polyline& path) const {
  if (path.empty()) return 0;
  if (path.size() == 1) return distance(path.front());
  const TriangleBvh& bvh = impl_->bvh();
  return least_over_segments(path, [&bvh](const Vec3& a, const Vec3& b, double upper) {
    return bvh.segment_distance(a, b, upper);
  });
}

bool SurfaceQueries::contains(const Vec3& p) const {
  return (*impl_->cgal().side)(to_point(p)) != CGAL::ON_UNBOUNDED_SIDE;
}

Polyline SurfaceQueries::climb(const Vec3& start, double tolerance, double first_step) const {
  Polyline visited{start};
  Vec3 p = start;
  Vec3 near = closest_point(p);
  double dp = (p - near).norm();
  double step = first_step > 0 ? std::min(first_step, 0.25 * dp) : 0.25 * dp;
  const Vec3 axes[6] = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                        -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  Vec3 q_near = Vec3::Zero();
  // One query per trial: the nearest point gives both the distance and the next direction.
  auto try_move = [&](const Vec3& direction) {
    if (direction.norm() < 1e-12) return false;
    const Vec3 q = p + step * direction.normalized();
    q_near = closest_point(q);
    const double dq = (q - q_near).norm();
    if (dq <= dp) return false;
    p = q;
    near = q_near;
    dp = dq;
    visited.push_back(q);
    step *= 2;  // grows again while the climb goes well (capped at a quarter of the distance)
    return true;
  };
  for (int iteration = 0; iteration < 1000 && step > tolerance && dp > 0; ++iteration) {
    step = std::min(step, 0.25 * dp);
    const Vec3 n = (p - near).normalized();
    if (try_move(n)) continue;
    // On the medial axis the nearest point jumps: the bisector of the two directions away from
    // the nearest points on either side rises on both.
    const Vec3 away_q = p + step * n - q_near;
    if (away_q.norm() > 0 && try_move(n + away_q.normalized())) continue;
    bool moved = false;
    for (const Vec3& axis : axes)
      if ((moved = try_move(axis))) break;
    if (!moved) step *= 0.5;
  }
  return visited;
}

namespace {

// The three corners of a face of the mesh, from its halfedge around.
std::array<Point, 3> face_corners(const Mesh& mesh, Mesh::Face_index face) {
  std::array<Point, 3> t;
  int k = 0;
  for (auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) t[k++] = mesh.point(v);
  return t;
}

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
    const std::array<Point, 3> t = face_corners(mesh_, primitive.id());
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
  const auto& cgal = impl_->cgal();
  BallTraversal traversal(cgal.mesh, c, radius);
  cgal.tree->traversal(c, traversal);
  return !traversal.hit();
}

bool SurfaceQueries::segment_meets_surface(const Vec3& a, const Vec3& b) const {
  if (a == b) return (*impl_->cgal().side)(to_point(a)) == CGAL::ON_BOUNDARY;
  return impl_->cgal().tree->do_intersect(K::Segment_3(to_point(a), to_point(b)));
}

double SurfaceQueries::segment_distance(const Vec3& a, const Vec3& b, double upper) const {
  if (segment_meets_surface(a, b)) return 0;
  return impl_->bvh().segment_distance(a, b, upper);
}

double polyline_surface_distance(const SurfaceQueries& surface, const Polyline& path) {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  if (path.size() == 1) return surface.distance(path.front());
  return least_over_segments(path, [&surface](const Vec3& a, const Vec3& b, double upper) {
    return surface.segment_distance(a, b, upper);
  });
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
