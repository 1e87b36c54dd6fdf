#pragma once
// Conversions between SurfaceMesh and CGAL's halfedge meshes (CGAL::Surface_mesh), for the
// stages that hand a surface to CGAL. Header-only and not installed: CGAL stays out of the
// public headers.

#include "cagebench/geometry/types.hpp"

#include <CGAL/boost/graph/iterator.h>

#include <array>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cagebench {

// The surface as a CGAL mesh: vertex i of the surface is the i-th vertex added, faces are added
// in order. A face that CGAL rejects (it would make the mesh non-manifold or inconsistently
// oriented) is left out and counted in *rejected_faces when given. Face indices must be valid.
template <class CgalMesh>
CgalMesh to_cgal(const SurfaceMesh& surface, std::size_t* rejected_faces = nullptr) {
  CgalMesh out;
  std::vector<typename CgalMesh::Vertex_index> index;
  index.reserve(surface.vertices.size());
  for (const Vec3& p : surface.vertices) index.push_back(out.add_vertex({p.x(), p.y(), p.z()}));
  std::size_t rejected = 0;
  for (const auto& f : surface.faces)
    if (out.add_face(index[f[0]], index[f[1]], index[f[2]]) == CgalMesh::null_face()) ++rejected;
  if (rejected_faces) *rejected_faces = rejected;
  return out;
}

// The CGAL triangle mesh as a SurfaceMesh: vertices in the mesh's order, faces in the mesh's
// order, each from its halfedge around. `vertex_index`, when given, receives the number of each
// vertex. Throws std::logic_error naming `what` when a face is not a triangle.
template <class CgalMesh>
SurfaceMesh from_cgal(const CgalMesh& mesh, const std::string& what,
                      std::map<typename CgalMesh::Vertex_index, int>* vertex_index = nullptr) {
  SurfaceMesh out;
  std::map<typename CgalMesh::Vertex_index, int> own_index;
  std::map<typename CgalMesh::Vertex_index, int>& index = vertex_index ? *vertex_index : own_index;
  for (auto v : mesh.vertices()) {
    index[v] = static_cast<int>(out.vertices.size());
    const auto& p = mesh.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : mesh.faces()) {
    std::array<int, 3> face{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k == 3) throw std::logic_error(what + ": a face is not a triangle");
      face[k++] = index.at(v);
    }
    if (k != 3) throw std::logic_error(what + ": a face is not a triangle");
    out.faces.push_back(face);
  }
  return out;
}

}  // namespace cagebench
