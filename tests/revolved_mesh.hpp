#pragma once
// Closed test surfaces of revolution, made here and not by the library's own recipes so that the
// tests check the library against meshes it did not make.

#include "cagebench/geometry/types.hpp"

#include <cmath>
#include <functional>
#include <numbers>

namespace cagebench::test_meshes {

// A closed surface of revolution about z: the profile radius(z) on [z0, z1], zero at both ends.
inline SurfaceMesh revolve(const std::function<double(double)>& radius, double z0, double z1,
                           int rings, int segments) {
  SurfaceMesh m;
  m.vertices.push_back({0, 0, z0});
  for (int i = 1; i < rings; ++i) {
    // Rings spaced evenly in the polar angle of a sphere, so that the caps are well resolved.
    const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * i / rings);
    const double z = z0 + (z1 - z0) * s;
    const double r = radius(z);
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * j / segments;
      m.vertices.push_back({r * std::cos(a), r * std::sin(a), z});
    }
  }
  m.vertices.push_back({0, 0, z1});
  const int top = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, ring(1, j + 1), ring(1, j)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  for (int j = 0; j < segments; ++j)
    m.faces.push_back({top, ring(rings - 1, j), ring(rings - 1, j + 1)});
  return m;
}

}  // namespace cagebench::test_meshes
