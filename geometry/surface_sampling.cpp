#include "cagebench/geometry/surface_sampling.hpp"

#include "cagebench/geometry/random.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace cagebench {

std::vector<Vec3> sample_surface(const SurfaceMesh& mesh, std::size_t count, std::uint64_t seed,
                                 double sigma) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0;
  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::vector<Vec3> points;
  if (!(total > 0)) return points;
  std::mt19937_64 engine(seed);
  auto normal = [&] {  // Box-Muller
    const double u = 1 - uniform01(engine), v = uniform01(engine);
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
  };
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double pick = uniform01(engine) * total;
    const std::size_t f = std::min<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) -
                                 cumulative.begin()),
        mesh.faces.size() - 1);
    const auto& face = mesh.faces[f];
    const double s = std::sqrt(uniform01(engine)), t = uniform01(engine);
    const Vec3 p = (1 - s) * mesh.vertices[face[0]] + s * (1 - t) * mesh.vertices[face[1]] +
                   s * t * mesh.vertices[face[2]];
    if (sigma > 0) {
      const double x = normal(), y = normal(), z = normal();
      points.push_back(p + sigma * Vec3(x, y, z));
    } else {
      points.push_back(p);
    }
  }
  return points;
}

}  // namespace cagebench
