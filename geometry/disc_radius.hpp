#pragma once
// Flat discs inside a solid: R(u), the radius of the largest flat disc centred at a point,
// maximised over sampled orientations and bounded from below soundly (docs/conditions.md, the
// disc condition).

#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/types.hpp"

#include <vector>

namespace cagebench {

// The closed cylinder of radius `radius` and half height `half_thickness` about `centre` and the
// unit `normal` (a flat disc for half_thickness 0).
struct Disc {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double radius = 0;
  double half_thickness = 0;
};

struct DiscSearchOptions {
  int directions = 32;       // normals sampled evenly over the half sphere (Fibonacci spiral)
  int refinement_steps = 4;  // halvings of the local search's step around the best normal
  double half_thickness = 0;
  std::vector<Vec3> hints;  // normals tried first (need not be unit; zero vectors are skipped)
};

// A sound lower bound on the radius of the largest closed cylinder about `centre` and the unit
// `normal`, of half height `half_thickness`, that meets no triangle of the surface: the BVH's
// slab_lateral_distance less 1e-9 of (|centre|_max + that distance) for rounding, at least 0.
// When `centre` lies in the solid's interior, every cylinder of a smaller radius lies in the
// interior too (it is connected, holds an interior point and misses the surface).
double disc_radius(const SurfaceQueries& surface, const Vec3& centre, const Vec3& normal,
                   double half_thickness = 0);

// The disc of largest disc_radius about `centre` over the sampled normals: the hints, the
// directions, then a local search (four neighbours of the best normal at a step that starts at
// the sampling's spacing and halves whenever none of them is better). Deterministic. A normal
// that cannot beat the best so far is dismissed as soon as the BVH shows it.
Disc largest_disc(const SurfaceQueries& surface, const Vec3& centre,
                  const DiscSearchOptions& options = {});

// largest_disc of every point, in parallel; result[i] belongs to centres[i].
std::vector<Disc> largest_discs(const SurfaceQueries& surface, const std::vector<Vec3>& centres,
                                const DiscSearchOptions& options = {});

}  // namespace cagebench
