#pragma once
// Tetrahedral meshes of closed surfaces (CGAL Mesh_3 behind a plain interface).

#include "cagebench/geometry/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace cagebench {

// A tetrahedral mesh of a solid: vertex positions, tetrahedra as vertex index quadruples (either
// orientation), and, when the mesher gave them, a flag per vertex that is 1 when the vertex lies
// on the solid's surface and the boundary triangles (counter-clockwise seen from outside). A mesh
// made of vertices and tetrahedra alone leaves the last two empty.
struct TetMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 4>> tets;
  std::vector<char> on_boundary;
  std::vector<std::array<int, 3>> boundary_faces;
};

// The signed volume of the tetrahedron abcd: positive when d lies on the side of abc from which
// a, b, c turn counter-clockwise.
double signed_tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// The faces of exactly one tetrahedron, outward, in the mesh's vertex indices, sorted by their
// sorted vertex indices (deterministic).
std::vector<std::array<int, 3>> exposed_faces(const TetMesh& mesh);

// The boundary of the tet mesh as a surface mesh: mesh.boundary_faces, or the exposed faces when
// it has none, in that order; the vertices are those of the faces, numbered in order of first
// use.
SurfaceMesh boundary_surface(const TetMesh& mesh);

// The most tetrahedra tetrahedralize builds: a cell size implying more is refused before
// meshing. Meshing takes about kTetMeshBytesPerTetrahedron bytes per tetrahedron (1,000,000 take
// about 450 MB and a minute or two), and fewer are allowed when CAGEBENCH_MAX_MEMORY
// (max_reader_memory, mesh/io.hpp) holds less.
constexpr double kMaxTetrahedra = 1'000'000;
constexpr double kTetMeshBytesPerTetrahedron = 450;

struct TetOptions {
  // Upper bound on the circumradius of the tetrahedra and on the surface facets' size (units of
  // the mesh). 0: default_cell_size of the surface.
  double cell_size = 0;
  // Upper bound on the distance between a surface facet and the input surface. 0: cell_size / 8.
  double facet_distance = 0;
  // Seed of CGAL's random generators, so that the same input gives the same mesh.
  unsigned int seed = 0;
  // What sets the cell size, for messages: an option ("--cell-size") or a scene's field.
  std::string cell_size_name = "the cell size";
};

// The number of tetrahedra tetrahedralize makes of `surface` at `cell_size`, estimated before
// meshing: 5 V / c^3 + 2 A / c^2 for the enclosed volume V and the area A (a cube meshed at 1/20
// to 1/80 of its side gets 0.83 to 0.86 times that).
double estimated_tetrahedra(const SurfaceMesh& surface, double cell_size);

// The largest number of tetrahedra tetrahedralize accepts: kMaxTetrahedra, or fewer when
// max_reader_memory() holds less than that many times kTetMeshBytesPerTetrahedron.
double tetrahedra_limit();

// The default cell size: 1/70 of the bounding box diagonal, which resolves parts down to about a
// tenth of the object's size (the libcgal-demo bear gives about 13k vertices).
double default_cell_size(const SurfaceMesh& surface);

// Tetrahedralises the solid bounded by `surface` (closed, outward, not self-intersecting; check
// with require_solid_surface first) with CGAL Mesh_3: interior vertices, boundary vertices on the
// surface, boundary facets within facet_distance of it. Separate components that do not nest are
// meshed one at a time (the mesher might miss a small one otherwise). An object whose diagonal
// lies outside [1/256, 256] is meshed scaled by a power of two (meshing_scale), so that one of
// any size (1e-12 m or 1e6 m) is meshed like one of 1 m. Deterministic for the same input and
// options. Throws InputError for an
// empty surface or one without extent, a non-positive cell size, a cell size whose
// estimated_tetrahedra passes tetrahedra_limit() (naming options.cell_size_name, the estimate, the
// limit and the smallest cell size within it), and when the mesher produces no tetrahedra.
TetMesh tetrahedralize(const SurfaceMesh& surface, const TetOptions& options = {});

// Writes the mesh in TetGen's format: `stem`.node (index, x, y, z, boundary marker) and
// `stem`.ele (index, four vertex indices), both 0-based. Each file appears complete or not at all.
void write_tetgen(const TetMesh& mesh, const std::string& stem);

}  // namespace cagebench
