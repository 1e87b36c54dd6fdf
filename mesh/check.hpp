#pragma once
// Checking and repairing surface meshes (CGAL Polygon Mesh Processing behind a plain interface).

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

// Everything `cagebench info` reports about a triangle mesh.
struct MeshReport {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t components = 0;             // edge-connected components of faces
  std::size_t boundary_edges = 0;         // edges with one incident face
  std::size_t non_manifold_edges = 0;     // edges with three or more incident faces
  std::size_t non_manifold_vertices = 0;  // vertices whose faces form more than one fan
  std::size_t degenerate_faces = 0;       // repeated corner or zero area
  std::size_t duplicate_faces = 0;        // same three vertices as an earlier face
  std::size_t isolated_vertices = 0;      // used by no face
  std::size_t duplicate_vertices = 0;     // same position as an earlier vertex
  bool closed = false;                    // no boundary edges
  bool manifold = false;                  // no non-manifold edges or vertices
  bool consistently_oriented = false;     // every interior edge used once in each direction
  bool self_intersecting = false;         // two non-adjacent faces meet (exact predicates)
  bool outward = false;                   // closed, consistent and enclosing positive volume
  double volume = 0;                      // signed enclosed volume (meaningful when closed)
  double area = 0;
  Box bbox;
};

// Analyses the mesh; never throws for a mesh that passes validate_mesh.
MeshReport analyze_mesh(const SurfaceMesh& mesh);

// True when the mesh is a closed, manifold, consistently oriented, outward and
// self-intersection-free surface, the kind the feature detectors need.
bool is_solid_surface(const MeshReport& report);

// What keeps the mesh from being a solid surface, one phrase each ("open (3 boundary edges)",
// "oriented inward", "enclosing no volume", ...); empty when is_solid_surface holds.
std::vector<std::string> solid_surface_problems(const MeshReport& report);

// Throws InputError naming what is wrong (solid_surface_problems) unless is_solid_surface holds;
// `what` names the input in the message.
void require_solid_surface(const MeshReport& report, const std::string& what);

struct RepairOptions {
  double merge_tolerance = 0;  // vertices closer than this are merged (0: identical only)
  bool keep_largest_component = false;
  bool merge = true;  // false: no vertices are merged (merge_tolerance is ignored)
};

// What repair_mesh changed, counted, with one sentence per kind of change.
struct RepairReport {
  std::size_t merged_vertices = 0;
  std::size_t removed_degenerate_faces = 0;
  std::size_t removed_duplicate_faces = 0;
  std::size_t removed_isolated_vertices = 0;
  std::size_t reoriented_faces = 0;
  std::size_t removed_components = 0;
  std::vector<std::string> changes;  // empty when nothing changed
};

// Merges duplicate vertices, removes degenerate and duplicate faces and unused vertices, orients
// the faces consistently and outward (per component where the surface is closed), and optionally
// keeps only the component with the most faces. The input is left unchanged.
SurfaceMesh repair_mesh(const SurfaceMesh& mesh, const RepairOptions& options,
                        RepairReport* report = nullptr);

// The edge-connected components of the faces, each a mesh of its own (its vertices in the order
// its faces first use them), in an order fixed by the mesh.
std::vector<SurfaceMesh> split_components(const SurfaceMesh& mesh);

// Signed volume enclosed by the faces (positive for a closed outward surface).
double signed_volume(const SurfaceMesh& mesh);

// Total area of the faces.
double surface_area(const SurfaceMesh& mesh);

// Bounding box of the vertices.
Box bounding_box(const SurfaceMesh& mesh);

}  // namespace cagebench
