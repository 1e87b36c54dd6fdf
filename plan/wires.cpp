#include "cagebench/plan/wires.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/surface_queries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace cagebench {
namespace {

// How far (in wire radii) every segment of the wire starts from the surface: more than the
// octagonal prism the collision world checks (1 / cos(pi / 8) = 1.08 radii).
constexpr double kClearRadii = 1.25;

// With the default radius, a wire that cannot be placed clear is tried this many times more, each
// half as thick (a thin part of the object can leave too little room): a thinner wire is a smaller
// obstacle around the same loop, so an escape is no harder to find.
constexpr int kThinnerWires = 3;

Vec3 face_normal(const SurfaceMesh& mesh, int face) {
  const auto& f = mesh.faces[face];
  const Vec3 n =
      (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::UnitZ();
}

// The loop's wire of `radius`, placed as wire_tools says; none when some segment cannot be
// placed clear of the surface. `size` is the object's bounding-box diagonal.
std::optional<WireTools> placed_wire(const Loop& loop, const SurfaceMesh& object,
                                     const SurfaceQueries& surface, double size, double radius) {
  WireTools result;
  result.radius = radius;
  const double on_surface = 1e-9 * size;
  const double near = kClearRadii * result.radius;

  // p moved out to `clear` from the surface when it is nearer (away from its nearest surface
  // point, again from the new one, which at a sharp vertex is another face); refuses a point
  // inside.
  auto placed = [&](Vec3 p, double clear) {
    SurfaceQueries::Nearest nearest = surface.nearest(p);
    if (nearest.distance > on_surface && surface.contains(p)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "the loop passes through the object (a point at [%.4g, %.4g, %.4g] m is "
                    "inside it)",
                    p.x(), p.y(), p.z());
      throw InputError(text);
    }
    for (int step = 0; step < 16 && nearest.distance < 0.999 * clear; ++step) {
      const Vec3 out = nearest.distance > on_surface ? Vec3((p - nearest.point).normalized())
                                                     : face_normal(object, nearest.triangle);
      p = nearest.point + clear * out;
      nearest = surface.nearest(p);
    }
    return p;
  };

  for (const Polyline& tool : loop.tools) {
    if (tool.size() < 2) continue;
    // Each loop point is moved out to its own clearance, twice the radius at first. Where a
    // segment still comes too near (a concave stretch), its ends go out farther and it is split.
    Polyline points = tool;
    std::vector<double> clear(points.size(), 2 * result.radius);
    Polyline wire;
    for (int round = 0;; ++round) {
      wire.clear();
      for (std::size_t i = 0; i < points.size(); ++i) wire.push_back(placed(points[i], clear[i]));
      Polyline split = {points.front()};
      std::vector<double> split_clear = {clear.front()};
      bool near_surface = false;
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        if (surface.segment_distance(wire[i], wire[i + 1]) <= near) {
          near_surface = true;
          split_clear.back() = std::min(1.5 * split_clear.back(), 8 * result.radius);
          split.push_back(0.5 * (points[i] + points[i + 1]));
          split_clear.push_back(std::min(1.5 * clear[i + 1], 8 * result.radius));
          split.push_back(points[i + 1]);
          split_clear.push_back(std::min(1.5 * clear[i + 1], 8 * result.radius));
        } else {
          split.push_back(points[i + 1]);
          split_clear.push_back(clear[i + 1]);
        }
      }
      if (!near_surface) break;
      if (round == 8) return std::nullopt;
      points = split;
      clear = split_clear;
    }
    // A point moved out of a narrow gap may have landed inside another part of the object (its
    // segments are then clear of the surface but inside): no wire at this radius.
    for (const Vec3& p : wire)
      if (surface.contains(p)) return std::nullopt;
    for (std::size_t i = 0; i < points.size(); ++i)
      result.largest_offset = std::max(result.largest_offset, (wire[i] - points[i]).norm());
    for (std::size_t i = 0; i + 1 < wire.size(); ++i)
      result.wires.push_back({wire[i], wire[i + 1], result.radius});
  }
  return result;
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
  const SurfaceQueries surface(object);
  const double first = radius > 0 ? radius : size / 200;
  const int tries = radius > 0 ? 1 : 1 + kThinnerWires;
  double r = first;
  for (int k = 0; k < tries; ++k, r /= 2)
    if (std::optional<WireTools> wire = placed_wire(loop, object, surface, size, r)) {
      if (wire->wires.empty()) throw InputError("the loop has no tool segment to make a wire of");
      return *wire;
    }
  char text[200];
  if (tries > 1)
    std::snprintf(text, sizeof text,
                  "the loop's wire cannot be placed clear of the object's surface (radius %.3g mm "
                  "down to %.3g mm); give a smaller --wire-radius",
                  first * 1000, r * 2 * 1000);
  else
    std::snprintf(text, sizeof text,
                  "the loop's wire cannot be placed clear of the object's surface (radius %.3g "
                  "mm); give a smaller --wire-radius",
                  first * 1000);
  throw InputError(text);
}

std::vector<OrientedBox> wire_boxes(const WireTools& wire) {
  std::vector<OrientedBox> boxes;
  boxes.reserve(wire.wires.size());
  for (const Capsule& c : wire.wires) {
    const Vec3 axis = c.b - c.a;
    const double length = axis.norm();
    if (!(length > 0)) continue;
    const Vec3 u = axis / length;
    const Vec3 across = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t = u.cross(across).normalized();
    OrientedBox box;
    box.center = 0.5 * (c.a + c.b);
    box.rotation.col(0) = u;
    box.rotation.col(1) = t;
    box.rotation.col(2) = u.cross(t);
    const double side = c.radius / std::sqrt(2.0);
    box.half_extents = Vec3(0.5 * length, side, side);
    boxes.push_back(box);
  }
  return boxes;
}

Loop opened_loop(const Loop& loop, double fraction) {
  Loop opened;
  for (const Polyline& tool : loop.tools) {
    double length = 0;
    for (std::size_t i = 0; i + 1 < tool.size(); ++i) length += (tool[i + 1] - tool[i]).norm();
    Polyline kept;
    double along = 0;
    for (std::size_t i = 0; i < tool.size(); ++i) {
      if (i > 0) along += (tool[i] - tool[i - 1]).norm();
      if (kept.size() >= 2 && along > (1 - fraction) * length) break;
      kept.push_back(tool[i]);
    }
    opened.tools.push_back(kept);
  }
  return opened;
}

}  // namespace cagebench
