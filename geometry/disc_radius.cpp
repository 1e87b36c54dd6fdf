#include "cagebench/geometry/disc_radius.hpp"

#include "cagebench/geometry/triangle_bvh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cagebench {
namespace {

// The lateral distance for `normal`, stopping early below `stop_below`, turned into a sound
// radius (rounding margin subtracted).
double sound_radius(const TriangleBvh& bvh, const Vec3& centre, const Vec3& normal,
                    double half_thickness, double stop_below) {
  const double lateral = bvh.slab_lateral_distance(centre, normal, half_thickness, stop_below);
  if (!std::isfinite(lateral)) return lateral;
  const double margin = 1e-9 * (centre.cwiseAbs().maxCoeff() + lateral);
  return std::max(0.0, lateral - margin);
}

// Fibonacci spiral over the half sphere z >= 0: n nearly evenly spaced unit vectors.
std::vector<Vec3> half_sphere_directions(int n) {
  std::vector<Vec3> out;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

}  // namespace

double disc_radius(const SurfaceQueries& surface, const Vec3& centre, const Vec3& normal,
                   double half_thickness) {
  return sound_radius(surface.bvh(), centre, normal.normalized(), half_thickness, 0);
}

Disc largest_disc(const SurfaceQueries& surface, const Vec3& centre,
                  const DiscSearchOptions& options) {
  const TriangleBvh& bvh = surface.bvh();
  Disc best;
  best.centre = centre;
  best.half_thickness = options.half_thickness;
  best.radius = -1;
  auto attempt = [&](const Vec3& normal) {
    if (!(normal.norm() > 0)) return false;
    const Vec3 n = normal.normalized();
    const double r = sound_radius(bvh, centre, n, options.half_thickness, best.radius);
    if (!(r > best.radius)) return false;
    best.radius = r;
    best.normal = n;
    return true;
  };
  for (const Vec3& hint : options.hints) attempt(hint);
  static const std::vector<Vec3> axes{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& axis : axes) attempt(axis);
  const int n = std::max(1, options.directions);
  for (const Vec3& d : half_sphere_directions(n)) attempt(d);
  double step = std::sqrt(2 * M_PI / n);
  // At most 64 moves in all, so that the work is bounded whatever the surface.
  for (int halving = 0, moves = 0; halving < options.refinement_steps && moves < 64; ++moves) {
    const Vec3 a = best.normal.unitOrthogonal(), b = best.normal.cross(a);
    const Vec3 centre_normal = best.normal;
    bool moved = false;
    for (const Vec3& dir : {a, Vec3(-a), b, Vec3(-b)})
      if (attempt(centre_normal + step * dir)) moved = true;
    if (!moved) {
      step *= 0.5;
      ++halving;
    }
  }
  if (!std::isfinite(best.radius)) best.radius = std::numeric_limits<double>::infinity();
  best.radius = std::max(best.radius, 0.0);
  return best;
}

std::vector<Disc> largest_discs(const SurfaceQueries& surface, const std::vector<Vec3>& centres,
                                const DiscSearchOptions& options) {
  surface.bvh();  // built before the threads start
  std::vector<Disc> result(centres.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, centres.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        result[i] = largest_disc(surface, centres[i], options);
                    });
  return result;
}

}  // namespace cagebench
