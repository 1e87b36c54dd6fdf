#pragma once
// Scanned-looking copies of surfaces, for tests and benchmarks of robustness to noise.

#include "cagebench/geometry/types.hpp"

#include <cstdint>

namespace cagebench {

// A copy of `mesh` with every vertex moved by a random vector of length at most `amplitude`
// (metres; uniform in the ball) and the faces kept, so that its genus is the same. Seeded and the
// same on every platform.
SurfaceMesh with_scan_noise(const SurfaceMesh& mesh, double amplitude, std::uint64_t seed);

}  // namespace cagebench
