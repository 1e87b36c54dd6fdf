#pragma once
// The scale at which CGAL's meshers (Mesh_3, Alpha_wrap_3) run on an object of any size.

#include <cmath>

namespace cagebench {

// Objects whose bounding-box diagonal lies in [kMeshedAsIsMin, kMeshedAsIsMax] metres (or units)
// are meshed as they are; others scaled by meshing_scale.
constexpr double kMeshedAsIsMin = 1.0 / 256, kMeshedAsIsMax = 256;

// 1 for a diagonal in [kMeshedAsIsMin, kMeshedAsIsMax]; otherwise the power of two that brings
// it into [1, 2). Scaling by a power of two is exact in floating point, so the mesher sees the
// same shape; unscaled, its filtered predicates fall back to exact arithmetic at nearly every
// call for coordinates far below 1 (a cube of 1e-12 m took over 300 s), and far above 1 its
// relative and absolute tolerances disagree. `diagonal` must be positive and finite.
inline double meshing_scale(double diagonal) {
  if (diagonal >= kMeshedAsIsMin && diagonal <= kMeshedAsIsMax) return 1;
  return std::ldexp(1.0, -std::ilogb(diagonal));
}

}  // namespace cagebench
