#pragma once
// The distance field the neck filtration runs on: every tet-mesh vertex's distance to the surface.

#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <vector>

namespace cagebench {

// The distance to the surface of every vertex of `mesh`: 0 for vertices on the boundary, the
// AABB-tree distance otherwise. Computed in parallel; the result does not depend on the threads.
std::vector<double> distance_field(const TetMesh& mesh, const SurfaceQueries& surface);

}  // namespace cagebench
