#pragma once
// Points spread over a triangle surface, the same on every platform for a given seed.

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cagebench {

// `count` points spread uniformly by area over the faces of `mesh`, each moved by isotropic
// Gaussian noise of standard deviation `sigma` (0: on the surface). Deterministic: std::mt19937_64
// seeded with `seed`, uniforms from its top 53 bits, normals by Box-Muller. Empty for a mesh
// without area.
std::vector<Vec3> sample_surface(const SurfaceMesh& mesh, std::size_t count, std::uint64_t seed,
                                 double sigma = 0);

}  // namespace cagebench
