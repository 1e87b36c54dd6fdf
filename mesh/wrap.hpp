#pragma once
// Turning a flawed triangle mesh (self-intersecting, open, non-manifold) into a solid surface by
// alpha wrapping (CGAL Alpha_wrap_3).

#include "cagebench/geometry/types.hpp"

namespace cagebench {

// A closed, 2-manifold, outward, self-intersection-free surface enclosing every face of `mesh`
// at distance about `offset`, following the input into cavities wider than about `alpha`
// (both in the mesh's units, both > 0; alpha near a twentieth of the thinnest part keeps its
// shape). Throws InputError for an empty mesh or non-positive alpha/offset.
SurfaceMesh alpha_wrap(const SurfaceMesh& mesh, double alpha, double offset);

}  // namespace cagebench
