#include "cagebench/plan/collision.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/surface_queries.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cagebench {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

// One piece of geometry at a fixed placement (in the body's start frame or the world), with the
// bounding sphere of the piece there.
struct Piece {
  Geometry geometry;
  Motion placement = Motion::Identity();
  Ball bound;
};

bool finite(const Vec3& v) {
  return v.allFinite();
}

// The rotation taking z to the direction of b - a (any rotation when a == b).
Eigen::Matrix3d z_to(const Vec3& direction) {
  const double length = direction.norm();
  if (length == 0) return Eigen::Matrix3d::Identity();
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), direction / length).toRotationMatrix();
}

void check_capsule(const Capsule& c, const std::string& what) {
  if (!finite(c.a) || !finite(c.b) || !std::isfinite(c.radius) || c.radius <= 0)
    throw InputError(what + ": expected finite end points and a positive radius");
}

Piece capsule_piece(const Capsule& c, const std::string& what) {
  check_capsule(c, what);
  const double length = (c.b - c.a).norm();
  Piece piece;
  piece.placement.linear() = z_to(c.b - c.a);
  piece.placement.translation() = 0.5 * (c.a + c.b);
  if (length == 0)
    piece.geometry = std::make_shared<fcl::Sphered>(c.radius);
  else
    piece.geometry = std::make_shared<fcl::Capsuled>(c.radius, length);
  piece.bound = {0.5 * (c.a + c.b), 0.5 * length + c.radius};
  return piece;
}

Piece ball_piece(const Ball& b, const std::string& what) {
  if (!finite(b.center) || !std::isfinite(b.radius) || b.radius <= 0)
    throw InputError(what + ": expected a finite centre and a positive radius");
  Piece piece;
  piece.geometry = std::make_shared<fcl::Sphered>(b.radius);
  piece.placement.translation() = b.center;
  piece.bound = b;
  return piece;
}

Piece box_piece(const OrientedBox& box, const std::string& what) {
  if (!finite(box.center) || !box.rotation.allFinite() || !box.half_extents.allFinite() ||
      box.half_extents.minCoeff() <= 0)
    throw InputError(what + ": expected a finite box with positive half extents");
  Piece piece;
  const Vec3 size = 2 * box.half_extents;
  piece.geometry = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  piece.placement.linear() = box.rotation;
  piece.placement.translation() = box.center;
  piece.bound = {box.center, box.half_extents.norm()};
  return piece;
}

// A sphere around every ball of `parts` (centre: the middle of their bounding box).
Ball bounding_ball(const std::vector<Ball>& parts) {
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity()), high = -low;
  for (const Ball& b : parts) {
    low = low.cwiseMin(b.center - Vec3::Constant(b.radius));
    high = high.cwiseMax(b.center + Vec3::Constant(b.radius));
  }
  Ball ball{0.5 * (low + high), 0};
  for (const Ball& b : parts)
    ball.radius = std::max(ball.radius, (b.center - ball.center).norm() + b.radius);
  return ball;
}

// The bounding-volume hierarchy of a triangle soup.
Geometry triangle_hierarchy(const std::vector<fcl::Vector3d>& vertices,
                            const std::vector<fcl::Triangle>& triangles) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

// Every wire capsule as an octagonal prism around its segment's cylinder (circumscribed), all in
// one hierarchy: one query for the whole wire instead of one per segment. The capsules' round
// ends are left to the neighbouring prisms (at the wire's two open ends they are left out).
Piece wire_piece(const std::vector<Capsule>& wires) {
  constexpr int kSides = 8;
  const double kPi = 3.14159265358979323846;
  const double widen = 1 / std::cos(kPi / kSides);
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  std::vector<Ball> bounds;
  for (std::size_t i = 0; i < wires.size(); ++i) {
    const Capsule& c = wires[i];
    check_capsule(c, "wire piece " + std::to_string(i));
    const Eigen::Matrix3d frame = z_to(c.b - c.a);
    const Vec3 ends[2] = {c.a, c.b};
    const std::size_t first = vertices.size();
    for (const Vec3& end : ends)
      for (int k = 0; k < kSides; ++k) {
        const double angle = 2 * kPi * k / kSides;
        vertices.push_back(end +
                           widen * c.radius *
                               (std::cos(angle) * frame.col(0) + std::sin(angle) * frame.col(1)));
      }
    auto at = [&](int end, int k) { return static_cast<int>(first + end * kSides + k % kSides); };
    for (int k = 0; k < kSides; ++k) {
      triangles.emplace_back(at(0, k), at(0, k + 1), at(1, k + 1));
      triangles.emplace_back(at(0, k), at(1, k + 1), at(1, k));
    }
    for (int k = 1; k + 1 < kSides; ++k) {
      triangles.emplace_back(at(0, 0), at(0, k + 1), at(0, k));
      triangles.emplace_back(at(1, 0), at(1, k), at(1, k + 1));
    }
    bounds.push_back({0.5 * (c.a + c.b), 0.5 * (c.b - c.a).norm() + widen * c.radius});
  }
  Piece piece;
  piece.geometry = triangle_hierarchy(vertices, triangles);
  piece.bound = bounding_ball(bounds);
  return piece;
}

std::string point_text(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.4g, %.4g, %.4g] m", p.x(), p.y(), p.z());
  return text;
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<Piece> body;   // in the body's start frame
  std::vector<Piece> tools;  // boxes first, then wires, in the world
  std::size_t box_count = 0;
  Ball body_sphere, tools_sphere;
  double thinnest_tool = std::numeric_limits<double>::infinity();
  PlanBody source;
  PlanTools source_tools;

  // The pieces of the body moved by `motion` and a tool whose bounding spheres are at least
  // `gap` apart cannot be closer than `gap`.
  double sphere_gap(const Piece& part, const Motion& motion, const Piece& tool) const {
    return (motion * part.bound.center - tool.bound.center).norm() - part.bound.radius -
           tool.bound.radius;
  }
};

CollisionWorld::CollisionWorld(const PlanBody& body, const PlanTools& tools)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.source = body;
  m.source_tools = tools;
  if (!body.surface.faces.empty()) {
    std::vector<fcl::Vector3d> vertices;
    vertices.reserve(body.surface.vertices.size());
    for (const Vec3& v : body.surface.vertices) {
      if (!finite(v)) throw InputError("the object has a non-finite vertex");
      vertices.push_back(v);
    }
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(body.surface.faces.size());
    const int n = static_cast<int>(vertices.size());
    for (const auto& f : body.surface.faces) {
      for (int v : f)
        if (v < 0 || v >= n) throw InputError("the object has a face index out of range");
      triangles.emplace_back(f[0], f[1], f[2]);
    }
    Piece piece;
    piece.geometry = triangle_hierarchy(vertices, triangles);
    std::vector<Ball> points;
    for (const Vec3& v : body.surface.vertices) points.push_back({v, 0});
    piece.bound = bounding_ball(points);
    m.body.push_back(piece);
  } else {
    for (std::size_t i = 0; i < body.capsules.size(); ++i)
      m.body.push_back(capsule_piece(body.capsules[i], "core capsule " + std::to_string(i)));
    for (std::size_t i = 0; i < body.balls.size(); ++i)
      m.body.push_back(ball_piece(body.balls[i], "core ball " + std::to_string(i)));
  }
  if (m.body.empty()) throw InputError("the object to plan for is empty");
  for (std::size_t i = 0; i < tools.boxes.size(); ++i) {
    m.tools.push_back(box_piece(tools.boxes[i], "box " + std::to_string(i)));
    m.thinnest_tool = std::min(m.thinnest_tool, 2 * tools.boxes[i].half_extents.minCoeff());
  }
  m.box_count = tools.boxes.size();
  if (!tools.wires.empty()) {
    m.tools.push_back(wire_piece(tools.wires));
    for (const Capsule& c : tools.wires) m.thinnest_tool = std::min(m.thinnest_tool, 2 * c.radius);
  }
  if (m.tools.empty()) throw InputError("no tools: give at least one box, gripper or loop");
  std::vector<Ball> parts;
  for (const Piece& p : m.body) parts.push_back(p.bound);
  m.body_sphere = bounding_ball(parts);
  parts.clear();
  for (const Piece& p : m.tools) parts.push_back(p.bound);
  m.tools_sphere = bounding_ball(parts);
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

Ball CollisionWorld::body_sphere() const {
  return impl_->body_sphere;
}
Ball CollisionWorld::tools_sphere() const {
  return impl_->tools_sphere;
}
double CollisionWorld::thinnest_tool() const {
  return impl_->thinnest_tool;
}
std::size_t CollisionWorld::tool_count() const {
  return impl_->tools.size();
}

std::string CollisionWorld::tool_name(int index) const {
  const Impl& m = *impl_;
  if (index < 0 || static_cast<std::size_t>(index) >= m.tools.size()) return "no tool";
  if (static_cast<std::size_t>(index) < m.box_count)
    return "box " + std::to_string(index) + " (centre " +
           point_text(m.source_tools.boxes[index].center) + ")";
  return "the wire (" + std::to_string(m.source_tools.wires.size()) + " pieces from " +
         point_text(m.source_tools.wires.front().a) + ")";
}

int CollisionWorld::colliding_tool(const Motion& motion) const {
  const Impl& m = *impl_;
  const fcl::CollisionRequestd request;
  for (std::size_t t = 0; t < m.tools.size(); ++t) {
    const Piece& tool = m.tools[t];
    for (const Piece& part : m.body) {
      if (m.sphere_gap(part, motion, tool) > 0) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(part.geometry.get(), motion * part.placement, tool.geometry.get(),
                       tool.placement, request, result) > 0)
        return static_cast<int>(t);
    }
  }
  return -1;
}

double CollisionWorld::clearance(const Motion& motion) const {
  const Impl& m = *impl_;
  double best = std::numeric_limits<double>::infinity();
  fcl::DistanceRequestd request;
  request.enable_signed_distance = false;
  for (const Piece& tool : m.tools)
    for (const Piece& part : m.body) {
      if (m.sphere_gap(part, motion, tool) >= best) continue;
      fcl::DistanceResultd result;
      const double d = fcl::distance(part.geometry.get(), motion * part.placement,
                                     tool.geometry.get(), tool.placement, request, result);
      best = std::min(best, std::max(0.0, d));
      if (best == 0) return 0;
    }
  return best;
}

std::optional<std::string> CollisionWorld::start_problem() const {
  const Impl& m = *impl_;
  const Motion start = Motion::Identity();
  if (const int t = colliding_tool(start); t >= 0)
    return "the object overlaps " + tool_name(t) + " at the start";
  if (m.source.surface.faces.empty()) return std::nullopt;
  const SurfaceQueries queries(m.source.surface);
  for (std::size_t b = 0; b < m.box_count; ++b)
    if (queries.contains(m.source_tools.boxes[b].center))
      return tool_name(static_cast<int>(b)) + " lies inside the object at the start";
  for (const Capsule& c : m.source_tools.wires)
    if (queries.contains(0.5 * (c.a + c.b)))
      return "a piece of the wire from " + point_text(c.a) + " lies inside the object at the start";
  const Vec3 vertex = m.source.surface.vertices[m.source.surface.faces[0][0]];
  for (std::size_t b = 0; b < m.box_count; ++b) {
    const OrientedBox& box = m.source_tools.boxes[b];
    const Vec3 local = box.rotation.transpose() * (vertex - box.center);
    if ((local.cwiseAbs() - box.half_extents).maxCoeff() <= 0)
      return "the object lies inside " + tool_name(static_cast<int>(b)) + " at the start";
  }
  return std::nullopt;
}

PlanBody core_body(const std::vector<KeptFeature>& features) {
  PlanBody body;
  for (const KeptFeature& f : features) {
    if (f.path.empty()) continue;
    if (f.path.size() == 1) body.balls.push_back({f.path.front(), f.thickness});
    for (std::size_t i = 0; i + 1 < f.path.size(); ++i)
      body.capsules.push_back({f.path[i], f.path[i + 1], f.thickness});
    if (f.end_radius > 0) {
      body.balls.push_back({f.path.front(), f.end_radius});
      body.balls.push_back({f.path.back(), f.end_radius});
    }
  }
  return body;
}

}  // namespace cagebench
