#pragma once
// Turning a flawed triangle mesh (self-intersecting, open, non-manifold) into a solid surface by
// alpha wrapping (CGAL Alpha_wrap_3).

#include "cagebench/geometry/types.hpp"

#include <string>

namespace cagebench {

// The most faces alpha_wrap makes: an alpha implying more is refused before wrapping. Wrapping
// takes about kWrapBytesPerFace bytes per output face (400,000 take about 800 MB and a minute or
// two), and fewer are allowed when CAGEBENCH_MAX_MEMORY (max_reader_memory, mesh/io.hpp) holds
// less.
constexpr double kMaxWrapFaces = 400'000;
constexpr double kWrapBytesPerFace = 2048;

// The number of faces alpha_wrap makes of `mesh` at `alpha`, estimated before wrapping: 1.6 A /
// alpha^2 for the mesh's area A (a box wrapped at 1/15 to 1/120 of its side gets 1.3 to 0.9
// times that; a mesh with inner faces gets fewer).
double estimated_wrap_faces(const SurfaceMesh& mesh, double alpha);

// The largest number of faces alpha_wrap accepts: kMaxWrapFaces, or fewer when
// max_reader_memory() holds less than that many times kWrapBytesPerFace.
double wrap_faces_limit();

// A closed, 2-manifold, outward, self-intersection-free surface enclosing every face of `mesh`
// at distance about `offset`, following the input into cavities wider than about `alpha`
// (both in the mesh's units, both > 0; alpha near a twentieth of the thinnest part keeps its
// shape). A mesh whose diagonal lies outside [1/256, 256] is wrapped scaled by a power of two
// (meshing_scale), as fast as one of 1 m. Throws InputError for an empty
// mesh or one without extent, non-positive alpha/offset, and an alpha whose estimated_wrap_faces
// passes wrap_faces_limit() (naming `alpha_name`, the estimate, the limit and the smallest alpha
// within it).
SurfaceMesh alpha_wrap(const SurfaceMesh& mesh, double alpha, double offset,
                       const std::string& alpha_name = "alpha");

}  // namespace cagebench
