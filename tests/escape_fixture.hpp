#pragma once
// Escape-trial scenes built for tests and benchmarks: a dumbbell meshed into tetrahedra on a
// Kuhn-split cubic grid (boundary vertices snapped onto the exact surface), a ring of static boxes
// around its bar, and the ring's loop.

#include "cagebench/sim/escape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <tuple>
#include <vector>

namespace cagebench::fixture {

// Dumbbell along z: balls of radius R centred at z = +-(L/2 + R), bar of radius r between them.
struct Dumbbell {
  double R = 0.05, r = 0.015, L = 0.1;
  double ball_z() const { return L / 2 + R; }
  // Signed distance (exact inside each part, a union of parts).
  double operator()(const Vec3& p) const {
    const double ball1 = (p - Vec3(0, 0, ball_z())).norm() - R;
    const double ball2 = (p - Vec3(0, 0, -ball_z())).norm() - R;
    const double bar = std::max(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - ball_z());
    return std::min({ball1, ball2, bar});
  }
};

// Tetrahedra of the solid {f < 0} inside box [lo, hi] on a grid of spacing h: each cube split into
// the 6 Kuhn tetrahedra around its main diagonal, kept when the centroid is inside; then every
// boundary vertex is moved onto the surface {f = 0} unless that would flatten a tetrahedron.
inline TetMesh grid_tets(const std::function<double(const Vec3&)>& f, const Vec3& lo,
                         const Vec3& hi, double h) {
  const Eigen::Vector3i n = ((hi - lo) / h).array().ceil().cast<int>();
  std::map<std::tuple<int, int, int>, int> ids;
  TetMesh mesh;
  auto vertex = [&](int i, int j, int k) {
    auto [it, fresh] = ids.try_emplace({i, j, k}, int(mesh.vertices.size()));
    if (fresh) mesh.vertices.push_back(lo + h * Vec3(i, j, k));
    return it->second;
  };
  const std::array<std::array<int, 3>, 6> perms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k)
        for (const auto& perm : perms) {
          std::array<int, 3> c = {i, j, k};
          std::array<std::array<int, 3>, 4> corner;
          corner[0] = c;
          for (int s = 0; s < 3; ++s) {
            c[perm[s]] += 1;
            corner[s + 1] = c;
          }
          Vec3 centroid = Vec3::Zero();
          for (const auto& q : corner) centroid += lo + h * Vec3(q[0], q[1], q[2]);
          if (f(centroid / 4) >= 0) continue;
          std::array<int, 4> tet;
          for (int s = 0; s < 4; ++s) tet[s] = vertex(corner[s][0], corner[s][1], corner[s][2]);
          mesh.tets.push_back(tet);
        }
  // Snap the boundary vertices onto the surface (Newton steps along the numerical gradient).
  std::vector<std::vector<int>> incident(mesh.vertices.size());
  for (int t = 0; t < int(mesh.tets.size()); ++t)
    for (int v : mesh.tets[t]) incident[v].push_back(t);
  auto volume = [&](int t) {
    const auto& q = mesh.tets[t];
    const auto& x = mesh.vertices;
    return (x[q[1]] - x[q[0]]).cross(x[q[2]] - x[q[0]]).dot(x[q[3]] - x[q[0]]);
  };
  std::vector<double> rest(mesh.tets.size());
  for (int t = 0; t < int(mesh.tets.size()); ++t) rest[t] = volume(t);
  std::map<std::array<int, 3>, int> face_count;
  for (const auto& q : mesh.tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> face;
      for (int s = 0, m = 0; s < 4; ++s)
        if (s != skip) face[m++] = q[s];
      std::sort(face.begin(), face.end());
      ++face_count[face];
    }
  std::vector<char> on_boundary(mesh.vertices.size(), 0);
  for (const auto& [face, count] : face_count)
    if (count == 1)
      for (int v : face) on_boundary[v] = 1;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!on_boundary[v]) continue;
    const Vec3 old = mesh.vertices[v];
    Vec3 x = old;
    for (int it = 0; it < 4; ++it) {
      const double e = 1e-6;
      const Vec3 g((f(x + Vec3(e, 0, 0)) - f(x - Vec3(e, 0, 0))) / (2 * e),
                   (f(x + Vec3(0, e, 0)) - f(x - Vec3(0, e, 0))) / (2 * e),
                   (f(x + Vec3(0, 0, e)) - f(x - Vec3(0, 0, e))) / (2 * e));
      if (g.squaredNorm() < 1e-12) break;
      x -= f(x) * g / g.squaredNorm();
    }
    if ((x - old).norm() > 0.6 * h) continue;
    mesh.vertices[v] = x;
    for (int t : incident[v])
      if (volume(t) * rest[t] <= 0 || std::abs(volume(t)) < 0.2 * std::abs(rest[t])) {
        mesh.vertices[v] = old;
        break;
      }
  }
  return mesh;
}

inline TetMesh dumbbell_tets(const Dumbbell& d, double h) {
  const double z = d.ball_z() + d.R + 2 * h;
  const double xy = d.R + 2 * h;
  // The grid passes through the origin so that the bar's axis lies on grid lines.
  const Vec3 lo(-h * std::ceil(xy / h), -h * std::ceil(xy / h), -h * std::ceil(z / h));
  return grid_tets(d, lo, -lo, h);
}

// `count` boxes around the z axis in the plane z = 0, inner faces tangent to the circle of radius
// `inner_radius`, `thickness` radially and 2 * half_height along z. Boxes whose index is in `skip`
// are left out (an opened ring).
inline std::vector<OrientedBox> ring_boxes(double inner_radius, double thickness,
                                           double half_height, int count,
                                           const std::vector<int>& skip = {}) {
  std::vector<OrientedBox> boxes;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < count; ++i) {
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
    const double a = 2 * pi * i / count;
    OrientedBox b;
    b.center = (inner_radius + thickness / 2) * Vec3(std::cos(a), std::sin(a), 0);
    b.rotation = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    b.half_extents =
        Vec3(thickness / 2, (inner_radius + thickness) * std::tan(pi / count), half_height);
    boxes.push_back(b);
  }
  return boxes;
}

// The circle of radius `radius` in the plane z = 0 as a plain closed loop.
inline Loop circle_loop(double radius, int segments = 32) {
  Polyline points;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * pi * i / segments;
    points.push_back(radius * Vec3(std::cos(a), std::sin(a), 0));
  }
  return Loop{{points}};
}

// The dumbbell caged by a ring of `inner_radius` around its bar; its neck runs between the ball
// centres, the kept core of each ball has radius `core`.
inline EscapeSetup dumbbell_in_ring(const Dumbbell& d, double h, double inner_radius,
                                    const std::vector<int>& skip = {}, double core = 0.035) {
  EscapeSetup s;
  s.tets = dumbbell_tets(d, h);
  s.object = boundary_surface(s.tets);
  s.obstacles = ring_boxes(inner_radius, 0.02, 0.01, 8, skip);
  s.loop = circle_loop(inner_radius);
  s.features.push_back(KeptFeature{{Vec3(0, 0, -d.ball_z()), Vec3(0, 0, d.ball_z())}, d.r, core});
  return s;
}

}  // namespace cagebench::fixture
