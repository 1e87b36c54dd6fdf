#include "cagebench/mesh/scan_noise.hpp"

#include "cagebench/geometry/random.hpp"

namespace cagebench {

SurfaceMesh with_scan_noise(const SurfaceMesh& mesh, double amplitude, std::uint64_t seed) {
  SurfaceMesh noisy = mesh;
  SplitMix64 random(seed);
  for (Vec3& p : noisy.vertices) {
    Vec3 step;
    do {
      step = Vec3(uniform01(random), uniform01(random), uniform01(random)) * 2 - Vec3::Ones();
    } while (step.squaredNorm() > 1);
    p += amplitude * step;
  }
  return noisy;
}

}  // namespace cagebench
