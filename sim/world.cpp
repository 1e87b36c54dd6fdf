#include "cagebench/sim/world.hpp"

#include "cagebench/base/error.hpp"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace cagebench {

namespace {

constexpr int kObjectGroup = 1;
constexpr int kGripperGroup = 2;
constexpr int kRayGroup = 4;
// Bullet rounds box edges by the margin; a tenth of a millimetre keeps GJK/EPA robust while the
// box keeps its full extents (btBoxShape subtracts the margin from its core).
constexpr btScalar kBoxMargin = 1e-4;

// The world keeps coordinates relative to the object's bounding-box centre so that Bullet's
// single-precision numbers stay accurate near the object.
btVector3 to_bt(const Vec3& p) {
  return btVector3(btScalar(p.x()), btScalar(p.y()), btScalar(p.z()));
}
Vec3 from_bt(const btVector3& p) {
  return Vec3(p.x(), p.y(), p.z());
}

// Separating-axis test of a triangle (given in the box's frame) against the box [-h, h]: true
// when their interiors overlap (touching does not count). The 13 candidate axes are the box's
// faces, the triangle's normal and the 9 edge-edge cross products.
bool triangle_overlaps_box(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& h) {
  const std::array<Vec3, 3> edges{b - a, c - b, a - c};
  std::array<Vec3, 13> axes;
  std::size_t n = 0;
  for (int k = 0; k < 3; ++k) axes[n++] = Vec3::Unit(k);
  axes[n++] = edges[0].cross(edges[1]);
  for (int k = 0; k < 3; ++k)
    for (const Vec3& e : edges) axes[n++] = Vec3::Unit(k).cross(e);
  for (const Vec3& axis : axes) {
    if (axis.squaredNorm() < 1e-30) continue;
    const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
    const double r =
        h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
    if (std::min({pa, pb, pc}) >= r || std::max({pa, pb, pc}) <= -r) return false;
  }
  return true;
}

}  // namespace

struct GripperWorld::Impl {
  GripperModel model;
  Vec3 origin = Vec3::Zero();
  double ray_length = 1;
  Vec3 first_object_vertex = Vec3::Zero();
  Box bounds;  // the object's bounding box (world coordinates)

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};

  std::vector<btScalar> vertices;
  std::vector<int> indices;
  std::vector<Vec3> surface_vertices;  // world coordinates, double precision
  std::vector<std::array<int, 3>> surface_faces;
  std::unique_ptr<btTriangleIndexVertexArray> mesh;
  std::unique_ptr<btBvhTriangleMeshShape> mesh_shape;
  btCollisionObject object;

  std::vector<std::unique_ptr<btBoxShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> boxes;
  std::vector<LinkBox> placed;  // the boxes at the last placement (world coordinates)
  std::vector<LinkBox> obstacles;

  Impl(const SurfaceMesh& surface, const GripperModel& m) : model(m) {
    if (surface.vertices.empty() || surface.faces.empty())
      throw InputError("collision world: the object mesh is empty");
    Box box{surface.vertices.front(), surface.vertices.front()};
    for (const Vec3& v : surface.vertices) {
      box.min = box.min.cwiseMin(v);
      box.max = box.max.cwiseMax(v);
    }
    bounds = box;
    origin = box.center();
    ray_length = 2 * box.diagonal() + 1;
    first_object_vertex = surface.vertices.front();
    surface_vertices = surface.vertices;
    surface_faces = surface.faces;
    for (const Vec3& v : surface.vertices) {
      const Vec3 local = v - origin;
      vertices.insert(vertices.end(),
                      {btScalar(local.x()), btScalar(local.y()), btScalar(local.z())});
    }
    for (const auto& f : surface.faces) indices.insert(indices.end(), f.begin(), f.end());
    mesh = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(surface.faces.size()), indices.data(), 3 * static_cast<int>(sizeof(int)),
        static_cast<int>(surface.vertices.size()), vertices.data(),
        3 * static_cast<int>(sizeof(btScalar)));
    mesh_shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
    mesh_shape->setMargin(0);
    object.setCollisionShape(mesh_shape.get());
    object.setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    world.addCollisionObject(&object, kObjectGroup, -1);

    for (const LinkBox& b : link_boxes(model, GripperPose{})) {
      auto shape = std::make_unique<btBoxShape>(to_bt(b.box.half_extents));
      shape->setMargin(kBoxMargin);
      auto body = std::make_unique<btCollisionObject>();
      body->setCollisionShape(shape.get());
      body->setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT);
      // Gripper boxes meet only the object: the self pairs are never tested.
      world.addCollisionObject(body.get(), kGripperGroup, kObjectGroup);
      shapes.push_back(std::move(shape));
      boxes.push_back(std::move(body));
    }
  }

  void place(const GripperPose& pose) {
    placed = link_boxes(model, pose);
    for (std::size_t i = 0; i < placed.size(); ++i) {
      const Eigen::Matrix3d& r = placed[i].box.rotation;
      btTransform t;
      t.setBasis(btMatrix3x3(btScalar(r(0, 0)), btScalar(r(0, 1)), btScalar(r(0, 2)),
                             btScalar(r(1, 0)), btScalar(r(1, 1)), btScalar(r(1, 2)),
                             btScalar(r(2, 0)), btScalar(r(2, 1)), btScalar(r(2, 2))));
      t.setOrigin(to_bt(placed[i].box.center - origin));
      boxes[i]->setWorldTransform(t);
      world.updateSingleAabb(boxes[i].get());
    }
  }

  // Contacts of box i with the object whose distance is at most max_distance.
  void box_contacts(std::size_t i, double max_distance, std::vector<Contact>& out) {
    struct Collector : btCollisionWorld::ContactResultCallback {
      const btCollisionObject* box = nullptr;
      double limit = 0;
      Vec3 origin;
      const LinkBox* names = nullptr;
      std::vector<Contact>* out = nullptr;
      btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                               const btCollisionObjectWrapper*, int, int) override {
        if (cp.getDistance() > limit) return 0;
        const bool box_is_a = w0->getCollisionObject() == box;
        Contact c;
        c.link = names->link;
        c.part = names->part;
        c.distance = cp.getDistance();
        const Vec3 a = from_bt(cp.getPositionWorldOnA()) + origin;
        const Vec3 b = from_bt(cp.getPositionWorldOnB()) + origin;
        const Vec3 n = from_bt(cp.m_normalWorldOnB);  // points from B towards A
        c.on_gripper = box_is_a ? a : b;
        c.on_object = box_is_a ? b : a;
        c.normal = box_is_a ? n : Vec3(-n);
        out->push_back(c);
        return 0;
      }
    } collector;
    collector.box = boxes[i].get();
    collector.limit = max_distance;
    collector.origin = origin;
    collector.names = &placed[i];
    collector.out = &out;
    collector.m_closestDistanceThreshold = btScalar(std::max(0.0, max_distance));
    world.contactPairTest(boxes[i].get(), &object, collector);
  }

  // Ray parity: is the world point inside the closed object surface?
  bool inside_object(const Vec3& p) {
    if ((p.array() < bounds.min.array()).any() || (p.array() > bounds.max.array()).any())
      return false;
    const Vec3 dir = Vec3(0.5377, 0.3119, 0.7831).normalized();
    const btVector3 from = to_bt(p - origin), to = to_bt(p - origin + ray_length * dir);
    btCollisionWorld::AllHitsRayResultCallback hits(from, to);
    hits.m_collisionFilterGroup = kRayGroup;
    hits.m_collisionFilterMask = kObjectGroup;
    world.rayTest(from, to, hits);
    std::vector<double> fractions(hits.m_hitFractions.size());
    for (int k = 0; k < hits.m_hitFractions.size(); ++k) fractions[k] = hits.m_hitFractions[k];
    std::sort(fractions.begin(), fractions.end());
    const double merge = 1e-7 / ray_length;
    std::size_t crossings = 0;
    for (std::size_t k = 0; k < fractions.size(); ++k)
      if (k == 0 || fractions[k] - fractions[k - 1] > merge) ++crossings;
    return crossings % 2 == 1;
  }

  // Distance from p (world) along the unit direction to the first surface crossing, or a
  // negative number when the ray meets nothing within ray_length.
  double first_crossing(const Vec3& p, const Vec3& dir) {
    const btVector3 from = to_bt(p - origin), to = to_bt(p - origin + ray_length * dir);
    btCollisionWorld::ClosestRayResultCallback hit(from, to);
    hit.m_collisionFilterGroup = kRayGroup;
    hit.m_collisionFilterMask = kObjectGroup;
    world.rayTest(from, to, hit);
    return hit.hasHit() ? hit.m_closestHitFraction * ray_length : -1;
  }

  // Does placed box i overlap a triangle of the object (exact separating-axis test in double
  // precision on the triangles Bullet's tree finds near the box)?
  bool box_meets_surface(std::size_t i) const {
    struct Finder : btTriangleCallback {
      const Impl* impl = nullptr;
      const OrientedBox* box = nullptr;
      bool found = false;
      void processTriangle(btVector3*, int, int triangle) override {
        if (found) return;
        const auto& f = impl->surface_faces[static_cast<std::size_t>(triangle)];
        const Eigen::Matrix3d rt = box->rotation.transpose();
        found = triangle_overlaps_box(rt * (impl->surface_vertices[f[0]] - box->center),
                                      rt * (impl->surface_vertices[f[1]] - box->center),
                                      rt * (impl->surface_vertices[f[2]] - box->center),
                                      box->half_extents);
      }
    } finder;
    finder.impl = this;
    finder.box = &placed[i].box;
    const Vec3 reach = placed[i].box.rotation.cwiseAbs() * placed[i].box.half_extents;
    const Vec3 centre = placed[i].box.center - origin;
    // Single-precision bounds, widened so that rounding never drops a triangle.
    const Vec3 pad = Vec3::Constant(1e-5 * (1 + centre.cwiseAbs().maxCoeff()));
    mesh_shape->processAllTriangles(&finder, to_bt(centre - reach - pad),
                                    to_bt(centre + reach + pad));
    return finder.found;
  }

  // The distances from p along +direction and -direction to the first surface crossings, when
  // p is inside the object and both rays cross the surface.
  std::optional<std::pair<double, double>> chord(const Vec3& p, const Vec3& direction) {
    if (direction.norm() < 1e-12 || !inside_object(p)) return std::nullopt;
    const Vec3 dir = direction.normalized();
    const double ahead = first_crossing(p, dir), behind = first_crossing(p, -dir);
    if (ahead < 0 || behind < 0) return std::nullopt;
    return std::make_pair(ahead, behind);
  }

  bool overlaps_obstacle() const {
    for (const LinkBox& b : placed)
      for (const LinkBox& o : obstacles)
        if (boxes_overlap(b.box, o.box)) return true;
    return false;
  }

  // Box i wholly inside the object, or the object wholly inside box i (no surface contact).
  bool enclosed(std::size_t i) {
    const LinkBox& b = placed[i];
    const Vec3 q = b.box.rotation.transpose() * (first_object_vertex - b.box.center);
    if ((q.cwiseAbs() - b.box.half_extents).maxCoeff() < 0) return true;
    return inside_object(b.box.center);
  }
};

GripperWorld::GripperWorld(const SurfaceMesh& object, const GripperModel& model)
    : impl_(std::make_unique<Impl>(object, model)) {}

GripperWorld::~GripperWorld() = default;

const GripperModel& GripperWorld::model() const {
  return impl_->model;
}

void GripperWorld::set_obstacles(std::vector<LinkBox> obstacles) {
  impl_->obstacles = std::move(obstacles);
}

double chord_length(GripperWorld& world, const Vec3& point, const Vec3& direction) {
  const auto c = world.impl_->chord(point, direction);
  return c ? c->first + c->second : std::numeric_limits<double>::infinity();
}

Vec3 chord_middle(GripperWorld& world, const Vec3& point, const Vec3& direction) {
  const auto c = world.impl_->chord(point, direction);
  return c ? Vec3(point + 0.5 * (c->first - c->second) * direction.normalized()) : point;
}

std::vector<Contact> contact_points(GripperWorld& world, const GripperPose& pose,
                                    double max_distance) {
  GripperWorld::Impl& w = *world.impl_;
  w.place(pose);
  std::vector<Contact> out;
  for (std::size_t i = 0; i < w.boxes.size(); ++i) w.box_contacts(i, max_distance, out);
  return out;
}

bool in_collision(GripperWorld& world, const GripperPose& pose) {
  GripperWorld::Impl& w = *world.impl_;
  w.place(pose);
  if (w.overlaps_obstacle()) return true;
  for (std::size_t i = 0; i < w.boxes.size(); ++i)
    if (w.box_meets_surface(i)) return true;
  for (std::size_t i = 0; i < w.boxes.size(); ++i)
    if (w.enclosed(i)) return true;
  return false;
}

double penetration_depth(GripperWorld& world, const GripperPose& pose) {
  GripperWorld::Impl& w = *world.impl_;
  double depth = 0;
  for (const Contact& c : contact_points(world, pose, 0)) depth = std::max(depth, -c.distance);
  // A box wholly inside counts at least as deep as its smallest half extent.
  for (std::size_t i = 0; i < w.boxes.size(); ++i)
    if (w.enclosed(i)) depth = std::max(depth, w.placed[i].box.half_extents.minCoeff());
  return depth;
}

MotionResult move_until_collision(GripperWorld& world, const GripperPose& start,
                                  const Vec3& direction, double max_distance, double resolution) {
  if (direction.norm() < 1e-12) throw std::invalid_argument("move_until_collision: zero direction");
  if (!(resolution > 0)) throw std::invalid_argument("move_until_collision: resolution <= 0");
  const Vec3 dir = direction.normalized();
  auto at = [&](double t) {
    GripperPose p = start;
    p.palm.pretranslate(t * dir);
    return p;
  };
  if (in_collision(world, start)) return {start, true, 0};
  const double step = std::max(resolution, 0.5 * world.model().thinnest_box);
  double free_t = 0;
  while (free_t < max_distance) {
    const double next = std::min(free_t + step, max_distance);
    if (!in_collision(world, at(next))) {
      free_t = next;
      continue;
    }
    double lo = free_t, hi = next;
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (in_collision(world, at(mid)) ? hi : lo) = mid;
    }
    return {at(lo), true, lo};
  }
  return {at(max_distance), false, max_distance};
}

MotionResult close_until_collision(GripperWorld& world, const GripperPose& pose,
                                   double resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("close_until_collision: resolution <= 0");
  const GripperModel& m = world.model();
  GripperPose start = pose;
  start.phi = std::clamp(pose.phi, m.phi_min, m.phi_max);
  auto at = [&](double phi) {
    GripperPose p = start;
    p.phi = phi;
    return p;
  };
  if (in_collision(world, start)) return {start, true, 0};
  const double speed = std::max(m.max_point_speed, 1e-9);
  const double step = std::max(resolution, 0.5 * m.thinnest_box) / speed;
  const double fine = resolution / speed;
  double free_phi = start.phi;
  while (free_phi > m.phi_min) {
    const double next = std::max(free_phi - step, m.phi_min);
    if (!in_collision(world, at(next))) {
      free_phi = next;
      continue;
    }
    double lo = next, hi = free_phi;  // lo collides, hi is free
    while (hi - lo > fine) {
      const double mid = 0.5 * (lo + hi);
      (in_collision(world, at(mid)) ? lo : hi) = mid;
    }
    return {at(hi), true, start.phi - hi};
  }
  return {at(m.phi_min), false, start.phi - m.phi_min};
}

Eigen::Matrix3d approach_frame(const Vec3& v1, const Vec3& v2) {
  if (v1.norm() < 1e-12) throw std::invalid_argument("approach_frame: zero approach vector");
  const Vec3 x = v1.normalized();
  const Vec3 y_raw = v2 - v2.dot(x) * x;
  if (y_raw.norm() < 1e-9 * std::max(1.0, v2.norm()))
    throw std::invalid_argument("approach_frame: closing vector parallel to the approach");
  const Vec3 y = y_raw.normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

std::optional<GripperPose> collision_free_eef_position(GripperWorld& world, const Vec3& v1,
                                                       const Vec3& v2, const Vec3& target,
                                                       double standoff, double max_backoff) {
  const GripperModel& m = world.model();
  GripperPose pose;
  pose.phi = m.phi_max;
  pose.palm.linear() = approach_frame(v1, v2);
  const Vec3 x = pose.palm.linear().col(0);
  double front = -std::numeric_limits<double>::infinity();
  for (const LinkBox& b : link_boxes(m, GripperPose{Eigen::Isometry3d::Identity(), m.phi_max}))
    for (int c = 0; c < 8; ++c) {
      const Vec3 s(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      front =
          std::max(front, (b.box.center + b.box.rotation * s.cwiseProduct(b.box.half_extents)).x());
    }
  const double step = std::max(standoff, 0.5 * m.thinnest_box);
  for (double back = 0; back <= max_backoff + 1e-12; back += step) {
    pose.palm.translation() = target - (front + standoff + back) * x;
    if (!in_collision(world, pose)) return pose;
  }
  return std::nullopt;
}

}  // namespace cagebench
