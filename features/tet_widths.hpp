#pragma once
// The disc-ended neck search's per-tetrahedron values, computed once and handed to the searches
// (find_necks keeps them in the content store, base/content_store.hpp).

#include "cagebench/features/necks.hpp"

#include <vector>

namespace cagebench {

// What the disc-ended neck search knows of each tetrahedron of a mesh: its centroid's distance d
// to the surface, the direction from its nearest surface point (unit z where they coincide) and
// the radius r of the flat disc about it normal to that direction (disc_radius; 0 when d is 0 or
// no disc closes).
struct TetWidths {
  std::vector<double> d, r;
  std::vector<Vec3> normal;
};

// The TetWidths of `mesh` measured to `surface`. Computed in parallel; the result does not
// depend on the threads.
TetWidths tet_widths(const TetMesh& mesh, const SurfaceQueries& surface);

// find_disc_ended_necks with the tet_widths of mesh and surface given. Throws
// std::invalid_argument when they are not one per tetrahedron.
DiscNeckSearch find_disc_ended_necks(const TetMesh& mesh, const SurfaceQueries& surface,
                                     const NeckOptions& options, const TetWidths& widths);

// find_necks of a tet mesh, its distance and `surface` (not null), with the tet_widths of mesh and
// *surface given (used when options.disc_ends).
NeckReport find_necks(const TetMesh& mesh, const std::vector<double>& distance,
                      const NeckOptions& options, const SurfaceQueries* surface,
                      const StageListener& listener, const TetWidths& widths);

}  // namespace cagebench
