#include "cagebench/sim/escape.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/geometry/distance.hpp"
#include "cagebench/geometry/random.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop

#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <tuple>

namespace cagebench {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Nodes anchored to a feature's rigid core keep this fraction of their mass (the core carries it).
constexpr double kAnchoredMassFraction = 0.05;
// Buckets of the soft body's sparse distance-field cache (Bullet's default is 2383): the cells of
// a trial near the tools number 10^4 to 10^5, so the default's chains were tens of cells long and
// the lookups a third of a trial's time. The values looked up do not depend on it.
constexpr int kSparseSdfBuckets = 131071;

btVector3 bt(const Vec3& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Vec3 eig(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}

btMatrix3x3 bt_basis(const Eigen::Matrix3d& m) {
  return btMatrix3x3(btScalar(m(0, 0)), btScalar(m(0, 1)), btScalar(m(0, 2)), btScalar(m(1, 0)),
                     btScalar(m(1, 1)), btScalar(m(1, 2)), btScalar(m(2, 0)), btScalar(m(2, 1)),
                     btScalar(m(2, 2)));
}

Vec3 random_unit(std::mt19937_64& rng) {
  const double z = 2 * uniform01(rng) - 1;
  const double phi = 2 * kPi * uniform01(rng);
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// One segment of the random load sequence.
struct Push {
  double until = 0;  // simulated time at which the next segment starts
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  Vec3 squeeze_axis = Vec3::UnitX();
  double squeeze = 0;  // signed peak acceleration (m/s^2); > 0 stretches
};

Push next_push(std::mt19937_64& rng, double now, const EscapeOptions& o, double force,
               double torque, double gravity) {
  Push p;
  p.until = now + o.segment_min + (o.segment_max - o.segment_min) * uniform01(rng);
  p.force = random_unit(rng) * (force * uniform01(rng));
  p.torque = random_unit(rng) * (torque * uniform01(rng));
  p.squeeze_axis = random_unit(rng);
  const double sign = uniform01(rng) < 0.5 ? -1.0 : 1.0;
  p.squeeze = sign * o.squeeze * gravity * uniform01(rng);
  return p;
}

// Mass, centre of mass and principal frame of a set of positively oriented tets (exact for a
// uniform density: the second moment of a tet is V/20 (sum x x^T + s s^T), s the vertex sum).
struct MassProperties {
  double mass = 0;
  Vec3 com = Vec3::Zero();
  Eigen::Matrix3d principal = Eigen::Matrix3d::Identity();  // columns: body axes in world space
  Vec3 moments = Vec3::Zero();
};

MassProperties mass_properties(const std::vector<Vec3>& nodes,
                               const std::vector<std::array<int, 4>>& tets, double density) {
  MassProperties m;
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Vec3 first = Vec3::Zero();
  double volume = 0;
  for (const auto& t : tets) {
    const Vec3 &a = nodes[t[0]], &b = nodes[t[1]], &c = nodes[t[2]], &d = nodes[t[3]];
    const double v = signed_tet_volume(a, b, c, d);
    volume += v;
    const Vec3 sum = a + b + c + d;
    first += v * sum / 4.0;
    second += v / 20.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + d * d.transpose() +
               sum * sum.transpose());
  }
  m.mass = density * volume;
  m.com = first / volume;
  const Eigen::Matrix3d cov = density * second - m.mass * m.com * m.com.transpose();
  const Eigen::Matrix3d inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  m.principal = eigen.eigenvectors();
  if (m.principal.determinant() < 0) m.principal.col(2) = -m.principal.col(2);
  m.moments = eigen.eigenvalues();
  return m;
}

// Mass properties of point masses `mass[i]` at nodes[i] for i in `ids`, each spread over a ball
// of radius `spread` (so that a row of nodes still has an invertible inertia).
MassProperties point_mass_properties(const std::vector<Vec3>& nodes,
                                     const std::vector<double>& mass, const std::vector<int>& ids,
                                     double spread) {
  MassProperties m;
  for (int i : ids) {
    m.mass += mass[i];
    m.com += mass[i] * nodes[i];
  }
  m.com /= m.mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int i : ids) {
    const Vec3 d = nodes[i] - m.com;
    inertia += mass[i] * ((d.squaredNorm() + 0.4 * spread * spread) * Eigen::Matrix3d::Identity() -
                          d * d.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  m.principal = eigen.eigenvectors();
  if (m.principal.determinant() < 0) m.principal.col(2) = -m.principal.col(2);
  m.moments = eigen.eigenvalues();
  return m;
}

// How far from a kept feature's path the soft body's nodes are anchored to its core: its
// thickness, grown by factors of 1.25 until every point of the path (sampled at `spacing`) has
// a node that close, so that a mesh coarser than the tube still holds the path all along.
double anchor_reach(const std::vector<Vec3>& nodes, const KeptFeature& f, double spacing) {
  if (!(f.thickness > 0) || f.path.empty()) return f.thickness;
  std::vector<Vec3> samples;
  for (std::size_t k = 0; k + 1 < f.path.size(); ++k) {
    const int n = std::max(1, int(std::ceil((f.path[k + 1] - f.path[k]).norm() / spacing)));
    for (int j = 0; j < n; ++j) samples.push_back(f.path[k] + (f.path[k + 1] - f.path[k]) * j / n);
  }
  samples.push_back(f.path.back());
  double needed = 0;  // the largest distance from a sample to its nearest node
  for (const Vec3& x : samples) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec3& v : nodes) nearest = std::min(nearest, (v - x).norm());
    needed = std::max(needed, nearest);
  }
  double reach = f.thickness;
  while (reach < needed) reach *= 1.25;
  return reach;
}

// Convex pieces of a rigid body: its tets clustered by centroid into cubic cells of edge `cell`
// (an ordered map: deterministic); each piece is the convex hull of a cluster's vertices, given
// in the body frame. Each hull covers its cluster; it exceeds the solid only where the surface
// is concave inside a cell, by less than the cell size.
struct Capsule {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // axis end points (equal: a sphere)
  double radius = 0;
};
struct Pieces {
  std::vector<std::vector<Vec3>> hulls;
  std::vector<Capsule> capsules;
  double min_extent = std::numeric_limits<double>::infinity();
};

Pieces convex_pieces(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets,
                     const MassProperties& m, double cell) {
  std::map<std::tuple<long, long, long>, std::set<int>> clusters;
  for (const auto& t : tets) {
    const Vec3 c = (nodes[t[0]] + nodes[t[1]] + nodes[t[2]] + nodes[t[3]]) / 4.0;
    const Vec3 k = (c / cell).array().floor();
    clusters[{long(k.x()), long(k.y()), long(k.z())}].insert(t.begin(), t.end());
  }
  Pieces pieces;
  for (const auto& [key, ids] : clusters) {
    std::vector<Vec3> points;
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int id : ids) {
      points.push_back(m.principal.transpose() * (nodes[id] - m.com));
      lo = lo.cwiseMin(nodes[id]);
      hi = hi.cwiseMax(nodes[id]);
    }
    pieces.min_extent = std::min(pieces.min_extent, (hi - lo).minCoeff());
    pieces.hulls.push_back(std::move(points));
  }
  return pieces;
}

// The kept feature itself as capsules in the body frame of `m`: the tube of radius `thickness`
// around every segment of `path`, and balls of radius `end_radius` at its two ends (when > 0).
Pieces feature_pieces(const KeptFeature& f, bool wide_parts, const MassProperties& m) {
  Pieces pieces;
  auto body = [&](const Vec3& x) -> Vec3 { return m.principal.transpose() * (x - m.com); };
  if (f.thickness > 0) {
    for (std::size_t k = 0; k + 1 < f.path.size(); ++k)
      pieces.capsules.push_back({body(f.path[k]), body(f.path[k + 1]), f.thickness});
    if (f.path.size() == 1)
      pieces.capsules.push_back({body(f.path[0]), body(f.path[0]), f.thickness});
    pieces.min_extent = 2 * f.thickness;
  }
  if (wide_parts && f.end_radius > 0 && !f.path.empty()) {
    for (const Vec3& end : {f.path.front(), f.path.back()})
      pieces.capsules.push_back({body(end), body(end), f.end_radius});
    pieces.min_extent = std::min(pieces.min_extent, 2 * f.end_radius);
  }
  return pieces;
}

// Everything a trial needs that does not depend on the trial: computed once, shared read-only.
struct Prepared {
  // Solid
  std::vector<Vec3> nodes;               // referenced tet vertices
  std::vector<std::array<int, 4>> tets;  // into nodes, positively oriented
  std::vector<double> node_mass;         // lumped: a quarter of each adjacent tet's mass
  double mass = 0;
  Vec3 com = Vec3::Zero();
  Eigen::Matrix3d principal = Eigen::Matrix3d::Identity();  // columns: body axes
  Vec3 principal_moments = Vec3::Zero();
  double size = 0;  // bounding-box diagonal of the surface
  double threshold = 0;
  double force = 0, torque = 0;
  double margin = 0;
  // Rigid
  Pieces pieces;                   // of the whole object
  std::vector<Vec3> surface_body;  // surface vertices in the body frame
  // Soft
  std::vector<std::array<int, 2>> edges;
  std::vector<double> rest_length;
  std::vector<std::array<int, 2>> bending;  // far corners of boundary triangles sharing an edge
  std::vector<double> bending_length;       // their rest distances
  double median_edge = 0;
  std::vector<char> stiff_edge;
  // A kept feature's core: a rigid body shaped as the feature (the tube around its path, the
  // balls of its wide parts) to which the soft body's nodes inside it are anchored; it carries
  // those nodes' mass.
  struct Region {
    std::vector<int> nodes;
    MassProperties mass;
    Pieces pieces;
  };
  std::vector<Region> regions;
  std::vector<int> boundary_nodes;
  std::vector<std::array<int, 3>> boundary_faces;
  struct WidePart {
    int node = -1;
    double end_radius = 0;
    double rest_size = 0;
  };
  std::vector<WidePart> wide_parts;
  double initial_wide_part = 0;
  int initial_overlap = 0;
  std::vector<Segment> loop_segments;
};

// The loop as segments: every tool segment and every gap, zero-length ones included.
std::vector<Segment> loop_segments(const Loop& loop) {
  std::vector<Segment> segments;
  const std::size_t n = loop.tools.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Polyline& tool = loop.tools[i];
    for (std::size_t k = 0; k + 1 < tool.size(); ++k) segments.push_back({tool[k], tool[k + 1]});
    const Polyline& next = loop.tools[(i + 1) % n];
    if (!tool.empty() && !next.empty()) segments.push_back({tool.back(), next.front()});
  }
  return segments;
}

// Bending links of a surface: for every edge shared by two triangles, the pair of their corners
// off the edge, once each, leaving out pairs that are already `edges` (sorted pairs) and pairs of
// one node. Ordered (deterministic).
std::vector<std::array<int, 2>> bending_pairs(const std::vector<std::array<int, 3>>& faces,
                                              const std::set<std::array<int, 2>>& edges) {
  std::map<std::array<int, 2>, std::vector<int>> opposite;  // edge -> corners off it
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      opposite[{std::min(a, b), std::max(a, b)}].push_back(c);
    }
  std::set<std::array<int, 2>> pairs;
  for (const auto& [edge, corners] : opposite)
    for (std::size_t i = 0; i < corners.size(); ++i)
      for (std::size_t j = i + 1; j < corners.size(); ++j) {
        const std::array<int, 2> pair{std::min(corners[i], corners[j]),
                                      std::max(corners[i], corners[j])};
        if (pair[0] != pair[1] && !edges.count(pair)) pairs.insert(pair);
      }
  return {pairs.begin(), pairs.end()};
}

void check_options(const EscapeSetup& s, const EscapeOptions& o) {
  if (s.tets.tets.empty() || s.tets.vertices.empty())
    throw InputError("escape trials need the object's tetrahedral mesh (no tetrahedra given)");
  if (loop_segments(s.loop).empty()) throw InputError("escape trials need a caging loop");
  if (o.trials < 1) throw InputError("escape: --trials must be at least 1");
  if (!(o.dt > 0) || o.dt > 1.0 / 480.0 + 1e-12)
    throw InputError("escape: the time step must be in (0, 1/480] s");
  if (!(o.sim_time > 0)) throw InputError("escape: the simulated time must be positive");
  if (!(o.density > 0)) throw InputError("escape: the density must be positive");
  if (o.solver_iterations < 1) throw InputError("escape: solver iterations must be at least 1");
  if (o.soft_iterations < 1) throw InputError("escape: soft iterations must be at least 1");
  if (!(o.segment_min > 0) || o.segment_max < o.segment_min)
    throw InputError("escape: push segments need 0 < segment_min <= segment_max");
  if (o.deformable && (!(o.stiffness > 0) || o.stiffness > 1 || !(o.feature_stiffness > 0) ||
                       o.feature_stiffness > 1))
    throw InputError("escape: stiffness values must be in (0, 1]");
  if (o.check_every < 1) throw InputError("escape: check_every must be at least 1");
  for (const auto& t : s.tets.tets)
    for (int v : t)
      if (v < 0 || v >= int(s.tets.vertices.size()))
        throw InputError("escape: a tetrahedron names a vertex that does not exist");
}

Prepared prepare(const EscapeSetup& s, const EscapeOptions& o) {
  check_options(s, o);
  Prepared p;
  // Compact the referenced vertices, orient every tet positively, drop flat ones.
  std::vector<int> index(s.tets.vertices.size(), -1);
  for (const auto& t : s.tets.tets) {
    std::array<int, 4> q;
    for (int k = 0; k < 4; ++k) {
      int& id = index[t[k]];
      if (id < 0) {
        id = int(p.nodes.size());
        p.nodes.push_back(s.tets.vertices[t[k]]);
      }
      q[k] = id;
    }
    const double v = signed_tet_volume(p.nodes[q[0]], p.nodes[q[1]], p.nodes[q[2]], p.nodes[q[3]]);
    if (v == 0) continue;
    if (v < 0) std::swap(q[2], q[3]);
    p.tets.push_back(q);
  }
  if (p.tets.empty()) throw InputError("escape: every tetrahedron is flat");

  // Mass properties; node masses lumped (a quarter of each adjacent tet's mass).
  p.node_mass.assign(p.nodes.size(), 0.0);
  for (const auto& t : p.tets) {
    const double v = signed_tet_volume(p.nodes[t[0]], p.nodes[t[1]], p.nodes[t[2]], p.nodes[t[3]]);
    for (int k = 0; k < 4; ++k) p.node_mass[t[k]] += o.density * v / 4.0;
  }
  const MassProperties whole = mass_properties(p.nodes, p.tets, o.density);
  p.mass = whole.mass;
  p.com = whole.com;
  p.principal = whole.principal;
  p.principal_moments = whole.moments;

  // Surface used for the escape distance: the given surface, else the tet boundary.
  const TetMesh compact{p.nodes, p.tets, {}, {}};
  p.boundary_faces = exposed_faces(compact);
  const SurfaceMesh boundary = boundary_surface(compact);
  const SurfaceMesh& surface = s.object.vertices.empty() ? boundary : s.object;
  Vec3 lo = surface.vertices.front(), hi = lo;
  for (const Vec3& v : surface.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  p.size = (hi - lo).norm();
  p.threshold = o.escape_threshold > 0 ? o.escape_threshold : 2 * p.size;
  p.force = o.force > 0 ? o.force : 3 * p.mass * o.gravity;
  // The automatic torque gives at most the angular acceleration force / (mass * size / 2) about
  // the axis of least inertia, so that no axis spins the object apart.
  p.torque =
      o.torque > 0 ? o.torque : p.principal_moments.minCoeff() * p.force / (p.mass * 0.5 * p.size);
  p.margin = std::min(0.001, 0.005 * p.size);
  p.loop_segments = loop_segments(s.loop);
  for (const Vec3& v : surface.vertices)
    p.surface_body.push_back(p.principal.transpose() * (v - p.com));

  const double cell = o.piece_size > 0 ? o.piece_size : p.size / 10;
  p.pieces = convex_pieces(p.nodes, p.tets, whole, cell);

  // Soft body: links along the unique tet edges, stiff inside the kept features.
  std::set<std::array<int, 2>> edge_set;
  for (const auto& t : p.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edge_set.insert({std::min(t[i], t[j]), std::max(t[i], t[j])});
  p.edges.assign(edge_set.begin(), edge_set.end());
  for (const auto& e : p.edges) p.rest_length.push_back((p.nodes[e[0]] - p.nodes[e[1]]).norm());
  if (o.deformable && o.bending_links) p.bending = bending_pairs(p.boundary_faces, edge_set);
  for (const auto& b : p.bending)
    p.bending_length.push_back((p.nodes[b[0]] - p.nodes[b[1]]).norm());
  std::vector<double> sorted = p.rest_length;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  p.median_edge = sorted[sorted.size() / 2];
  // The kept features together form one core (a double fork's two paths cross).
  std::vector<char> in_region(p.nodes.size(), 0);
  for (const KeptFeature& f : s.features) {
    const double reach = anchor_reach(p.nodes, f, p.median_edge);
    for (int i = 0; i < int(p.nodes.size()); ++i) {
      const Vec3& x = p.nodes[i];
      const bool core = f.thickness > 0 && point_polyline_distance(x, f.path) <= reach;
      const bool wide = o.keep_wide_parts && f.end_radius > 0 && !f.path.empty() &&
                        ((x - f.path.front()).norm() <= f.end_radius ||
                         (x - f.path.back()).norm() <= f.end_radius);
      if (core || wide) in_region[i] = 1;
    }
  }
  Prepared::Region region;
  for (int i = 0; i < int(p.nodes.size()); ++i)
    if (in_region[i]) region.nodes.push_back(i);
  if (!region.nodes.empty()) {  // else too thin to hold a node: nothing to anchor
    std::vector<double> core_mass(p.nodes.size(), 0.0);
    for (int i : region.nodes) core_mass[i] = (1 - kAnchoredMassFraction) * p.node_mass[i];
    region.mass = point_mass_properties(p.nodes, core_mass, region.nodes, 0.5 * p.median_edge);
    for (const KeptFeature& f : s.features) {
      const Pieces pieces = feature_pieces(f, o.keep_wide_parts, region.mass);
      region.pieces.capsules.insert(region.pieces.capsules.end(), pieces.capsules.begin(),
                                    pieces.capsules.end());
      region.pieces.min_extent = std::min(region.pieces.min_extent, pieces.min_extent);
    }
    if (!region.pieces.capsules.empty()) p.regions.push_back(std::move(region));
  }
  for (const auto& e : p.edges) p.stiff_edge.push_back(in_region[e[0]] && in_region[e[1]] ? 1 : 0);
  std::vector<char> on_boundary(p.nodes.size(), 0);
  for (const auto& f : p.boundary_faces)
    for (int v : f) on_boundary[v] = 1;
  for (int i = 0; i < int(p.nodes.size()); ++i)
    if (on_boundary[i]) p.boundary_nodes.push_back(i);
  // Wide parts: the end points of features with an end radius, tracked as their nearest node.
  p.initial_wide_part = std::numeric_limits<double>::infinity();
  for (const KeptFeature& f : s.features) {
    if (f.end_radius <= 0 || f.path.empty()) continue;
    for (const Vec3& end : {f.path.front(), f.path.back()}) {
      int best = 0;
      for (int i = 1; i < int(p.nodes.size()); ++i)
        if ((p.nodes[i] - end).squaredNorm() < (p.nodes[best] - end).squaredNorm()) best = i;
      Prepared::WidePart w{best, f.end_radius, 0};
      double size = std::numeric_limits<double>::infinity();
      for (const auto& tri : p.boundary_faces)
        size = std::min(
            size, (p.nodes[best] - closest_point_on_triangle(p.nodes[best], p.nodes[tri[0]],
                                                             p.nodes[tri[1]], p.nodes[tri[2]]))
                      .norm());
      w.rest_size = size;
      p.initial_wide_part = std::min(p.initial_wide_part, size);
      p.wide_parts.push_back(w);
    }
  }
  if (p.wide_parts.empty()) p.initial_wide_part = 0;
  // Tools that start inside the object would throw it out: count the surface vertices inside.
  for (const Vec3& v : surface.vertices)
    for (const OrientedBox& b : s.obstacles) {
      const Vec3 local = b.rotation.transpose() * (v - b.center);
      if ((local.cwiseAbs() - b.half_extents).maxCoeff() < 0) {
        ++p.initial_overlap;
        break;
      }
    }
  return p;
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// The static obstacles of a world; owns the shapes and bodies.
struct Obstacles {
  std::vector<std::unique_ptr<btBoxShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  Obstacles(const std::vector<OrientedBox>& boxes, btDiscreteDynamicsWorld& world, double margin,
            double friction) {
    for (const OrientedBox& b : boxes) {
      auto shape = std::make_unique<btBoxShape>(bt(b.half_extents));
      shape->setMargin(btScalar(std::min(margin, 0.5 * b.half_extents.minCoeff())));
      btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
      info.m_startWorldTransform = btTransform(bt_basis(b.rotation), bt(b.center));
      info.m_friction = btScalar(friction);
      auto body = std::make_unique<btRigidBody>(info);
      world.addRigidBody(body.get());
      shapes.push_back(std::move(shape));
      bodies.push_back(std::move(body));
    }
  }
  void remove(btDiscreteDynamicsWorld& world) {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

// A dynamic rigid body made of convex hulls; owns its shapes.
struct RigidCompound {
  btCompoundShape compound{true};
  std::vector<std::unique_ptr<btConvexShape>> hulls;
  std::unique_ptr<btRigidBody> body;
  RigidCompound(const MassProperties& m, const Pieces& pieces, double margin, double friction) {
    btTransform identity;
    identity.setIdentity();
    for (const auto& piece : pieces.hulls) {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vec3& v : piece) hull->addPoint(bt(v), false);
      hull->recalcLocalAabb();
      hull->setMargin(btScalar(margin));
      compound.addChildShape(identity, hull.get());
      hulls.push_back(std::move(hull));
    }
    for (const Capsule& c : pieces.capsules) {
      const Vec3 axis = c.b - c.a;
      std::unique_ptr<btConvexShape> shape;
      if (axis.norm() > 1e-12)
        shape = std::make_unique<btCapsuleShape>(btScalar(c.radius), btScalar(axis.norm()));
      else
        shape = std::make_unique<btSphereShape>(btScalar(c.radius));
      const Eigen::Matrix3d rotation =
          axis.norm() > 1e-12
              ? Eigen::Quaterniond::FromTwoVectors(Vec3::UnitY(), axis).toRotationMatrix()
              : Eigen::Matrix3d::Identity();
      compound.addChildShape(btTransform(bt_basis(rotation), bt(0.5 * (c.a + c.b))), shape.get());
      hulls.push_back(std::move(shape));
    }
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(m.mass), nullptr, &compound,
                                                  bt(m.moments));
    info.m_startWorldTransform = btTransform(bt_basis(m.principal), bt(m.com));
    info.m_friction = btScalar(friction);
    body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    // Continuous collision detection: a swept sphere inside the thinnest piece.
    body->setCcdMotionThreshold(btScalar(0.25 * pieces.min_extent));
    body->setCcdSweptSphereRadius(btScalar(0.2 * pieces.min_extent));
  }
};

MassProperties whole_body(const Prepared& p) {
  MassProperties m;
  m.mass = p.mass;
  m.com = p.com;
  m.principal = p.principal;
  m.moments = p.principal_moments;
  return m;
}

TrialResult rigid_trial(const Prepared& p, const EscapeSetup& s, const EscapeOptions& o,
                        std::uint64_t seed) {
  TrialResult r;
  r.seed = seed;
  std::mt19937_64 rng(seed);
  const Vec3 gravity = random_unit(rng) * o.gravity;

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(bt(gravity));
  world.getSolverInfo().m_numIterations = o.solver_iterations;
  Obstacles obstacles(s.obstacles, world, p.margin, o.friction);

  RigidCompound object(whole_body(p), p.pieces, p.margin, o.friction);
  btRigidBody& body = *object.body;
  world.addRigidBody(&body);

  const long steps = long(std::ceil(o.sim_time / o.dt - 1e-9));
  Push push = next_push(rng, 0, o, p.force, p.torque, o.gravity);
  for (long step = 0; step < steps; ++step) {
    const double now = step * o.dt;
    while (now >= push.until) push = next_push(rng, push.until, o, p.force, p.torque, o.gravity);
    body.applyCentralForce(bt(push.force));
    body.applyTorque(bt(push.torque));
    world.stepSimulation(btScalar(o.dt), 0, btScalar(o.dt));
    ++r.steps;
    r.sim_time = (step + 1) * o.dt;
    if ((step + 1) % o.check_every != 0 && step + 1 != steps) continue;
    const btTransform& tf = body.getCenterOfMassTransform();
    const Vec3 origin = eig(tf.getOrigin());
    if (!finite(origin)) {
      r.unstable = true;
      break;
    }
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rot(i, j) = tf.getBasis()[i][j];
    double distance = std::numeric_limits<double>::infinity();
    for (const Vec3& v : p.surface_body)
      distance = std::min(distance, distance_to_segments(origin + rot * v, p.loop_segments));
    r.max_distance = std::max(r.max_distance, distance);
    r.final_position = origin;
    if (distance > p.threshold) {
      r.escaped = true;
      break;
    }
  }
  world.removeRigidBody(&body);
  obstacles.remove(world);
  return r;
}

TrialResult soft_trial(const Prepared& p, const EscapeSetup& s, const EscapeOptions& o,
                       std::uint64_t seed) {
  TrialResult r;
  r.seed = seed;
  std::mt19937_64 rng(seed);
  const Vec3 gravity = random_unit(rng) * o.gravity;

  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(bt(gravity));
  world.getSolverInfo().m_numIterations = o.solver_iterations;
  btSoftBodyWorldInfo& wi = world.getWorldInfo();
  wi.m_broadphase = &broadphase;
  wi.m_dispatcher = &dispatcher;
  wi.m_gravity = bt(gravity);
  wi.air_density = 0;
  wi.water_density = 0;
  wi.m_sparsesdf.Initialize(kSparseSdfBuckets);
  // Sample the obstacles' distance fields finely enough for millimetre contacts.
  wi.m_sparsesdf.setDefaultVoxelsz(btScalar(0.5 * p.median_edge));
  wi.m_sparsesdf.Reset();
  Obstacles obstacles(s.obstacles, world, p.margin, o.friction);

  std::vector<btVector3> x;
  std::vector<btScalar> m;
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    x.push_back(bt(p.nodes[i]));
    m.push_back(btScalar(p.node_mass[i]));
  }
  auto* body = new btSoftBody(&wi, int(x.size()), x.data(), m.data());
  const double soft_k = stiffness_for_iterations(o.stiffness, o.soft_iterations);
  const double stiff_k = stiffness_for_iterations(o.feature_stiffness, o.soft_iterations);
  btSoftBody::Material* soft = body->appendMaterial();
  soft->m_kLST = btScalar(soft_k);
  soft->m_kAST = btScalar(soft_k);
  soft->m_kVST = btScalar(soft_k);
  btSoftBody::Material* stiff = body->appendMaterial();
  stiff->m_kLST = btScalar(stiff_k);
  stiff->m_kAST = btScalar(stiff_k);
  stiff->m_kVST = btScalar(stiff_k);
  for (std::size_t e = 0; e < p.edges.size(); ++e)
    body->appendLink(p.edges[e][0], p.edges[e][1], p.stiff_edge[e] ? stiff : soft, false);
  for (const auto& b : p.bending) body->appendLink(b[0], b[1], soft, false);
  body->m_cfg.piterations = o.soft_iterations;
  body->m_cfg.kDF = btScalar(o.friction);
  body->m_cfg.kDP = btScalar(0.005);
  body->m_cfg.kCHR = 1;
  body->m_cfg.collisions = btSoftBody::fCollision::SDF_RS;
  body->getCollisionShape()->setMargin(btScalar(p.margin));
  body->setActivationState(DISABLE_DEACTIVATION);
  body->m_cfg.kAHR = 1;
  // Kept features: rigid cores the soft body's nodes inside them are anchored to.
  std::vector<std::unique_ptr<RigidCompound>> cores;
  for (const auto& region : p.regions) {
    auto core = std::make_unique<RigidCompound>(region.mass, region.pieces, p.margin, o.friction);
    world.addRigidBody(core->body.get());
    for (int i : region.nodes) {
      body->setMass(i, btScalar(kAnchoredMassFraction * p.node_mass[i]));
      body->appendAnchor(i, core->body.get(), true, 1);
    }
    cores.push_back(std::move(core));
  }
  world.addSoftBody(body);

  // Inertia about the centre of mass from the lumped masses, to turn torques into node forces.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    const Vec3 d = p.nodes[i] - p.com;
    inertia += p.node_mass[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  const Eigen::Matrix3d inertia_inv = inertia.inverse();
  std::vector<double> body_mass(p.nodes.size());
  for (std::size_t i = 0; i < p.nodes.size(); ++i)
    body_mass[i] = 1 / double(body->m_nodes[int(i)].m_im);
  const double extent = 0.5 * p.size;

  std::vector<Vec3> pos(p.nodes.size());
  const long steps = long(std::ceil(o.sim_time / o.dt - 1e-9));
  Push push = next_push(rng, 0, o, p.force, p.torque, o.gravity);
  r.min_wide_part = p.wide_parts.empty() ? 0 : std::numeric_limits<double>::infinity();
  for (long step = 0; step < steps; ++step) {
    const double now = step * o.dt;
    while (now >= push.until) push = next_push(rng, push.until, o, p.force, p.torque, o.gravity);
    Vec3 com = Vec3::Zero();
    for (std::size_t i = 0; i < pos.size(); ++i) {
      pos[i] = eig(body->m_nodes[int(i)].m_x);
      com += p.node_mass[i] * pos[i];
    }
    com /= p.mass;
    if (!finite(com)) {
      r.unstable = true;
      break;
    }
    const Vec3 accel = push.force / p.mass;
    const Vec3 spin = inertia_inv * push.torque;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const Vec3 d = pos[i] - com;
      const Vec3 a = accel + spin.cross(d) +
                     push.squeeze * (d.dot(push.squeeze_axis) / extent) * push.squeeze_axis;
      body->addForce(bt(Vec3(body_mass[i] * a)), int(i));
    }
    for (std::size_t k = 0; k < cores.size(); ++k) {
      btRigidBody& core = *cores[k]->body;
      const Vec3 d = eig(core.getCenterOfMassPosition()) - com;
      const Vec3 a = accel + spin.cross(d) +
                     push.squeeze * (d.dot(push.squeeze_axis) / extent) * push.squeeze_axis;
      core.applyCentralForce(bt(Vec3(p.regions[k].mass.mass * a)));
      core.applyTorque(bt(Vec3(p.regions[k].mass.mass / p.mass * push.torque)));
    }
    world.stepSimulation(btScalar(o.dt), 0, btScalar(o.dt));
    ++r.steps;
    r.sim_time = (step + 1) * o.dt;
    if ((step + 1) % o.check_every != 0 && step + 1 != steps) continue;
    for (std::size_t i = 0; i < pos.size(); ++i) pos[i] = eig(body->m_nodes[int(i)].m_x);
    bool ok = true;
    for (const Vec3& v : pos) ok = ok && finite(v);
    if (!ok) {
      r.unstable = true;
      break;
    }
    for (std::size_t e = 0; e < p.edges.size(); ++e) {
      const double l = (pos[p.edges[e][0]] - pos[p.edges[e][1]]).norm();
      r.max_strain = std::max(r.max_strain, std::abs(l / p.rest_length[e] - 1));
    }
    for (const auto& w : p.wide_parts) {
      double size = std::numeric_limits<double>::infinity();
      for (const auto& tri : p.boundary_faces)
        size = std::min(size, (pos[w.node] - closest_point_on_triangle(pos[w.node], pos[tri[0]],
                                                                       pos[tri[1]], pos[tri[2]]))
                                  .norm());
      r.min_wide_part = std::min(r.min_wide_part, size);
      if (size < (1 - o.feature_tolerance) * std::min(w.end_radius, w.rest_size))
        r.kept_feature = false;
    }
    double distance = std::numeric_limits<double>::infinity();
    for (int i : p.boundary_nodes)
      distance = std::min(distance, distance_to_segments(pos[i], p.loop_segments));
    r.max_distance = std::max(r.max_distance, distance);
    if (distance > p.threshold) {
      r.escaped = true;
      break;
    }
  }
  Vec3 com = Vec3::Zero();
  for (std::size_t i = 0; i < p.nodes.size(); ++i)
    com += p.node_mass[i] * eig(body->m_nodes[int(i)].m_x);
  r.final_position = com / p.mass;
  r.deformed = r.max_strain >= o.min_strain;
  world.removeSoftBody(body);
  delete body;
  for (auto& core : cores) world.removeRigidBody(core->body.get());
  obstacles.remove(world);
  return r;
}

TrialResult run_prepared(const Prepared& p, const EscapeSetup& s, const EscapeOptions& o,
                         std::uint64_t seed) {
  return o.deformable ? soft_trial(p, s, o, seed) : rigid_trial(p, s, o, seed);
}

}  // namespace

double stiffness_for_iterations(double stiffness, int iterations) {
  if (stiffness >= 1) return 1;
  return 1 - std::pow(1 - stiffness, double(kStiffnessReferenceIterations) / iterations);
}

std::uint64_t trial_seed(std::uint64_t seed, int index) {
  return splitmix64(splitmix64(seed) ^ (0xD1B54A32D192ED03ull * std::uint64_t(index + 1)));
}

EscapeReport run_escape_trials(const EscapeSetup& setup, const EscapeOptions& options,
                               const StageListener& listener) {
  const Prepared p = prepare(setup, options);
  EscapeReport report;
  report.trials = options.trials;
  report.deformable = options.deformable;
  report.threshold = p.threshold;
  report.object_size = p.size;
  report.mass = p.mass;
  report.force = p.force;
  report.torque = p.torque;
  report.rigid_pieces = int(p.pieces.hulls.size());
  report.soft_nodes = int(p.nodes.size());
  report.soft_links = int(p.edges.size() + p.bending.size());
  report.initial_wide_part = p.initial_wide_part;
  report.initial_overlap = p.initial_overlap;
  report.min_wide_part = p.initial_wide_part;
  report.results.resize(options.trials);
  tbb::parallel_for(0, options.trials, [&](int i) {
    const StageScope stage(listener, Stage::kEscapeTrial, std::size_t(i));
    report.results[i] = run_prepared(p, setup, options, trial_seed(options.seed, i));
  });
  for (const TrialResult& r : report.results) {
    if (r.unstable) {
      ++report.unstable;
      continue;
    }
    if (r.escaped) {
      ++report.escapes;
      report.escape_seeds.push_back(r.seed);
      if (options.deformable && r.kept_feature) ++report.escapes_keeping_feature;
    }
    if (r.deformed) ++report.deformed_trials;
    report.max_distance = std::max(report.max_distance, r.max_distance);
    report.max_strain = std::max(report.max_strain, r.max_strain);
    if (options.deformable && !p.wide_parts.empty())
      report.min_wide_part = std::min(report.min_wide_part, r.min_wide_part);
    report.sim_time += r.sim_time;
  }
  return report;
}

TrialResult run_escape_trial(const EscapeSetup& setup, const EscapeOptions& options,
                             std::uint64_t seed) {
  return run_prepared(prepare(setup, options), setup, options, seed);
}

double max_edge_strain(const TetMesh& rest, const std::vector<Vec3>& deformed) {
  double strain = 0;
  for (const auto& t : rest.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double l0 = (rest.vertices[t[i]] - rest.vertices[t[j]]).norm();
        const double l = (deformed[t[i]] - deformed[t[j]]).norm();
        if (l0 > 0) strain = std::max(strain, std::abs(l / l0 - 1));
      }
  return strain;
}

double distance_to_loop(const Vec3& p, const Loop& loop) {
  return distance_to_segments(p, loop_segments(loop));
}

}  // namespace cagebench
