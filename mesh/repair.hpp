#pragma once
// Making a flawed mesh solid: cleaning, stitching, hole filling, the union of overlapping shells,
// and alpha wrapping as the last resort (CGAL Polygon Mesh Processing and Alpha_wrap_3 behind a
// plain interface), with the distance the repair moved the surface.

#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/check.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

// How far a repaired surface lies from the surface it was made from (in the mesh's units).
struct SurfaceDeviation {
  double hausdorff = 0;  // see surface_deviation
  double relative = 0;   // hausdorff / bounding-box diagonal of the reference
};

// The Hausdorff distance between a solid and the surface it was made from, measured on samples
// (every vertex and about 20 000 points spread by area on each surface, deterministic): the
// larger of (a) the farthest point of `solid` from `reference` and (b) the farthest point of
// `reference` outside the solid from `solid`. Points of `reference` inside the solid (the hidden
// inner parts of overlapping shells) are not counted; a repair that moves the outer surface
// inwards or outwards is counted by (a) or (b). `solid` must be closed and manifold.
SurfaceDeviation surface_deviation(const SurfaceMesh& reference, const SurfaceMesh& solid);

struct SolidRepairOptions {
  bool clean_always = false;  // clean (merge, drop degenerate faces) even a solid mesh
  double tolerance = 0.01;    // largest deviation allowed, as a fraction of the diagonal
  // The largest share of the surface that hole filling may add (area of the patches over the area
  // of the filled surface): a mesh with more missing is one side of an object, not a solid.
  double max_filled_area = 0.25;
};

struct SolidRepair {
  SurfaceMesh mesh;                // closed, manifold, outward, free of self-intersections
  std::vector<std::string> steps;  // one sentence per change, in the order done; empty: unchanged
  // Measured against the input with its holes filled: a filled hole adds a surface the input did
  // not have, so it is reported as a step with its size, not as deviation.
  SurfaceDeviation deviation;
  bool wrapped = false;   // the last resort, alpha wrapping, was needed
  RepairReport cleaning;  // what the cleaning step counted (all zero when it did not run)
};

// Makes `mesh` solid, doing only what is needed, in this order: cleaning (merge identical
// vertices, drop degenerate and duplicate faces and unused vertices, orient each closed part
// outward); stitching borders and filling holes (up to options.max_filled_area of the surface);
// the union of overlapping closed shells (exact corefinement); for a surface crossing itself,
// cutting it along the crossings and keeping the outer surface (exact autorefinement), else
// remeshing around the crossings; last, an alpha wrap whose alpha comes from the object's
// diagonal and its thinnest part (the offset a thirtieth of alpha), halved while the deviation
// exceeds the tolerance. Throws InputError "<what>: <reason>" when no step gives a solid within the
// tolerance: too much of the surface missing, unfillable holes, the deviation reached (naming
// --repair-tolerance), an empty mesh.
SolidRepair repair_to_solid(const SurfaceMesh& mesh, const SolidRepairOptions& options,
                            const std::string& what);

}  // namespace cagebench
