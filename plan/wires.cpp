#include "cagebench/plan/wires.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/surface_queries.hpp"

#include <algorithm>
#include <cstdio>

namespace cagebench {
namespace {

Vec3 face_normal(const SurfaceMesh& mesh, int face) {
  const auto& f = mesh.faces[face];
  const Vec3 n =
      (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::UnitZ();
}

}  // namespace

WireTools wire_tools(const Loop& loop, const SurfaceMesh& object, double radius) {
  if (object.vertices.empty() || object.faces.empty())
    throw InputError("the loop's wire needs the object's surface");
  Vec3 low = object.vertices.front(), high = low;
  for (const Vec3& v : object.vertices) {
    low = low.cwiseMin(v);
    high = high.cwiseMax(v);
  }
  const double size = (high - low).norm();
  WireTools result;
  result.radius = radius > 0 ? radius : size / 200;
  const double clear = 2 * result.radius;
  const double on_surface = 1e-9 * size;
  const SurfaceQueries surface(object);

  // Moves p out to `clear` from the surface when it is nearer; refuses a point inside.
  auto placed = [&](const Vec3& p) {
    const SurfaceQueries::Nearest nearest = surface.nearest(p);
    if (nearest.distance > on_surface && surface.contains(p)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "the loop passes through the object (a point at [%.4g, %.4g, %.4g] m is "
                    "inside it)",
                    p.x(), p.y(), p.z());
      throw InputError(text);
    }
    if (nearest.distance >= clear) return p;
    const Vec3 out = nearest.distance > on_surface ? Vec3((p - nearest.point).normalized())
                                                   : face_normal(object, nearest.triangle);
    const Vec3 moved = nearest.point + clear * out;
    result.largest_offset = std::max(result.largest_offset, (moved - p).norm());
    return moved;
  };

  for (const Polyline& tool : loop.tools) {
    if (tool.size() < 2) continue;
    Polyline points;
    for (const Vec3& p : tool) points.push_back(placed(p));
    // Subdivide the segments that still come nearer than the radius (a concave stretch).
    for (int round = 0; round < 6; ++round) {
      Polyline refined = {points.front()};
      bool changed = false;
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        if (surface.segment_distance(points[i], points[i + 1]) <= result.radius) {
          refined.push_back(placed(0.5 * (points[i] + points[i + 1])));
          changed = true;
        }
        refined.push_back(points[i + 1]);
      }
      points = refined;
      if (!changed) break;
    }
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      if (surface.segment_distance(points[i], points[i + 1]) <= result.radius)
        throw InputError(
            "the loop's wire cannot be placed clear of the object's surface; give a smaller "
            "--wire-radius");
      result.wires.push_back({points[i], points[i + 1], result.radius});
    }
  }
  if (result.wires.empty()) throw InputError("the loop has no tool segment to make a wire of");
  return result;
}

}  // namespace cagebench
