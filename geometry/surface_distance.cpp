#include "cagebench/geometry/surface_distance.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/triangle_bvh.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/internal/Side_of_triangle_mesh/Point_inside_vertical_ray_cast.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

namespace cagebench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

}  // namespace

// Distances and nearest points come from a TriangleBvh (nearest box first, exact pruning, a
// closed-form point-triangle projection): the same values as CGAL's AABB-tree distance up to
// rounding, several times faster. The CGAL AABB tree serves the exact inside test and is built on
// its first use.
struct SurfaceDistance::Impl {
  explicit Impl(const SurfaceMesh& surface) : bvh(surface) {
    // A triangle soup: the distance needs no connectivity, so a non-manifold surface (a mesher's
    // boundary can pinch at a thin part) is fine.
    triangles.reserve(surface.faces.size());
    for (const auto& f : surface.faces) {
      triangles.emplace_back(to_point(surface.vertices[f[0]]), to_point(surface.vertices[f[1]]),
                             to_point(surface.vertices[f[2]]));
    }
  }
  const Tree& tree() const {
    std::call_once(tree_built, [this] {
      cgal_tree.insert(triangles.begin(), triangles.end());
      cgal_tree.build();
    });
    return cgal_tree;
  }

  TriangleBvh bvh;
  std::vector<Triangle> triangles;
  mutable std::once_flag tree_built;
  mutable Tree cgal_tree;
};

SurfaceDistance::SurfaceDistance(const SurfaceMesh& surface) {
  if (surface.faces.empty()) throw InputError("surface distance: the surface has no faces");
  impl_ = std::make_unique<Impl>(surface);
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

double SurfaceDistance::distance(const Vec3& p) const {
  return std::sqrt(impl_->bvh.nearest(p).squared_distance);
}

Vec3 SurfaceDistance::closest_point(const Vec3& p) const {
  return impl_->bvh.nearest(p).point;
}

SurfaceDistance::Nearest SurfaceDistance::nearest(const Vec3& p, int hint_triangle) const {
  const TriangleBvh::Nearest n = impl_->bvh.nearest(p, hint_triangle);
  return {n.point, std::sqrt(n.squared_distance), n.triangle};
}

std::vector<double> SurfaceDistance::distances(const std::vector<Vec3>& points) const {
  std::vector<double> result(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        result[i] = distance(points[i]);
                    });
  return result;
}

double SurfaceDistance::min_distance_along(const Vec3& a, const Vec3& b, double tolerance) const {
  const double length = (b - a).norm();
  const double fa = distance(a);
  const double fb = distance(b);
  double best = std::min(fa, fb);
  if (length == 0) return best;
  tolerance = std::max(tolerance, 1e-12 * std::max(1.0, length));
  // Branch and bound over sub-intervals [t0, t1] of the parameter: the distance is 1-Lipschitz,
  // so over an interval with end values f0, f1 and length l it is at least (f0 + f1 - l) / 2.
  struct Interval {
    double t0, t1, f0, f1;
  };
  std::vector<Interval> stack{{0.0, 1.0, fa, fb}};
  double pruned_bound = best;
  while (!stack.empty()) {
    const Interval iv = stack.back();
    stack.pop_back();
    const double l = (iv.t1 - iv.t0) * length;
    const double bound = 0.5 * (iv.f0 + iv.f1 - l);
    if (bound >= best - tolerance) {
      pruned_bound = std::min(pruned_bound, std::max(bound, 0.0));
      continue;
    }
    const double tm = 0.5 * (iv.t0 + iv.t1);
    const double fm = distance(a + tm * (b - a));
    best = std::min(best, fm);
    stack.push_back({iv.t0, tm, iv.f0, fm});
    stack.push_back({tm, iv.t1, fm, iv.f1});
  }
  return std::min(best, pruned_bound);
}

double SurfaceDistance::min_distance_along(const Polyline& path, double tolerance) const {
  if (path.empty()) return 0;
  if (path.size() == 1) return distance(path.front());
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    m = std::min(m, min_distance_along(path[i], path[i + 1], tolerance));
  return m;
}

bool SurfaceDistance::contains(const Vec3& p) const {
  // Ray parity with exact predicates over the same tree (CGAL's Side_of_triangle_mesh test).
  const Point q = to_point(p);
  const Tree& tree = impl_->tree();
  const CGAL::Bbox_3 box = tree.bbox();
  if (q.x() < box.xmin() || q.x() > box.xmax() || q.y() < box.ymin() || q.y() > box.ymax() ||
      q.z() < box.zmin() || q.z() > box.zmax())
    return false;
  return CGAL::internal::Point_inside_vertical_ray_cast<Kernel, Tree>()(q, tree) !=
         CGAL::ON_UNBOUNDED_SIDE;
}

Polyline SurfaceDistance::climb(const Vec3& start, double tolerance, double first_step) const {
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


}  // namespace cagebench
