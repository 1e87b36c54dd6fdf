#include "cagebench/mesh/tet_mesh.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/content_store.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/cache_codec.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/meshing_scale.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/version.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace cagebench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Domain = CGAL::Polyhedral_mesh_domain_3<CgalMesh, Kernel>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;

// The surface as a CGAL mesh. Throws InputError when it is not a manifold triangle mesh.
CgalMesh manifold_cgal_mesh(const SurfaceMesh& surface) {
  std::size_t rejected = 0;
  CgalMesh mesh = to_cgal<CgalMesh>(surface, &rejected);
  if (rejected > 0) throw InputError("tetrahedralize: the surface is not a manifold triangle mesh");
  return mesh;
}

// Splits the surface into its vertex-connected components (each with its own vertex numbering).
std::vector<SurfaceMesh> components(const SurfaceMesh& surface) {
  std::vector<int> parent(surface.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& f : surface.faces) {
    parent[find(f[1])] = find(f[0]);
    parent[find(f[2])] = find(f[0]);
  }
  std::map<int, int> component_of_root;
  std::vector<SurfaceMesh> parts;
  std::vector<int> local(surface.vertices.size(), -1);
  for (const auto& f : surface.faces) {
    const int root = find(f[0]);
    auto [it, inserted] = component_of_root.emplace(root, static_cast<int>(parts.size()));
    if (inserted) parts.emplace_back();
    SurfaceMesh& part = parts[it->second];
    std::array<int, 3> face{};
    for (int k = 0; k < 3; ++k) {
      if (local[f[k]] < 0) {
        local[f[k]] = static_cast<int>(part.vertices.size());
        part.vertices.push_back(surface.vertices[f[k]]);
      }
      face[k] = local[f[k]];
    }
    part.faces.push_back(face);
  }
  return parts;
}

// True when some component lies inside another one (a cavity or a nested shell).
bool nested(const std::vector<SurfaceMesh>& parts) {
  std::vector<Box> boxes;
  for (const SurfaceMesh& part : parts) boxes.push_back(bounding_box(part));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = 0; j < parts.size(); ++j) {
      if (i == j) continue;
      const Vec3& p = parts[i].vertices.front();
      if ((p.array() < boxes[j].min.array()).any() || (p.array() > boxes[j].max.array()).any())
        continue;
      if (SurfaceQueries(parts[j]).contains(p)) return true;
    }
  }
  return false;
}

// Meshes one domain bounded by `surface` (all its components at once).
TetMesh mesh_domain(const SurfaceMesh& surface, double cell_size, double facet_distance,
                    unsigned int seed) {
  // Mesh_3 draws from CGAL's default generator and the domain's own one: seed both.
  CGAL::get_default_random() = CGAL::Random(seed);
  CGAL::Random domain_random(seed);
  const CgalMesh cgal_surface = manifold_cgal_mesh(surface);
  Domain domain(cgal_surface, &domain_random);

  namespace params = CGAL::parameters;
  const Criteria criteria(params::facet_angle = 25, params::facet_size = cell_size,
                          params::facet_distance = facet_distance,
                          params::cell_radius_edge_ratio = 3, params::cell_size = cell_size);
  const Complex complex =
      CGAL::make_mesh_3<Complex>(domain, criteria, params::no_perturb(), params::no_exude());

  TetMesh result;
  std::unordered_map<Triangulation::Vertex_handle, int, CGAL::Handle_hash_function> index;
  auto vertex_index = [&](Triangulation::Vertex_handle v) {
    auto [it, inserted] = index.emplace(v, static_cast<int>(result.vertices.size()));
    if (inserted) {
      const auto& p = v->point().point();
      result.vertices.emplace_back(p.x(), p.y(), p.z());
      result.on_boundary.push_back(v->in_dimension() < 3 ? 1 : 0);
    }
    return it->second;
  };
  for (auto c = complex.cells_in_complex_begin(); c != complex.cells_in_complex_end(); ++c) {
    result.tets.push_back({vertex_index(c->vertex(0)), vertex_index(c->vertex(1)),
                           vertex_index(c->vertex(2)), vertex_index(c->vertex(3))});
  }
  // Facet s of cell c has vertices (s+1, s+2, s+3) mod 4; the order is flipped as in CGAL's
  // facets_in_complex_3_to_triangle_soup so that the normal points out of the solid.
  for (auto f = complex.facets_in_complex_begin(); f != complex.facets_in_complex_end(); ++f) {
    const auto cell = f->first;
    const int s = f->second;
    std::array<int, 3> face{};
    for (int i = 1; i < 4; ++i) face[i - 1] = vertex_index(cell->vertex((s + i) & 3));
    if (complex.is_in_complex(cell) == (s % 2 == 1)) std::swap(face[0], face[1]);
    result.boundary_faces.push_back(face);
  }
  return result;
}

// Throws InputError when meshing `surface` at `cell_size` would pass tetrahedra_limit().
void require_within_limit(const SurfaceMesh& surface, double cell_size, const std::string& name) {
  const double limit = tetrahedra_limit();
  const double estimate = estimated_tetrahedra(surface, cell_size);
  if (estimate <= limit) return;
  // Each term of the estimate within half the limit keeps the sum within it.
  const double volume = std::abs(signed_volume(surface)), area = surface_area(surface);
  const double smallest =
      std::max(std::cbrt(5 * volume / (limit / 2)), std::sqrt(2 * area / (limit / 2)));
  const std::string why =
      limit < kMaxTetrahedra
          ? " (what CAGEBENCH_MAX_MEMORY=" + std::to_string(max_reader_memory()) +
                " bytes holds at " + number_text(kTetMeshBytesPerTetrahedron) + " bytes each)"
          : "";
  throw InputError(name + " " + number_text(cell_size) + " implies about " + number_text(estimate) +
                   " tetrahedra for this object, more than the limit of " + number_text(limit) +
                   why + ": use a cell size of at least " + number_text(smallest));
}

// The version of tetrahedralize's meshes in the content store's keys: bumped when the same input
// and options give another mesh.
constexpr std::uint32_t kTetMeshCacheVersion = 1;

// tetrahedralize's mesh of `surface` (diagonal `diagonal`), computed.
TetMesh mesh_solid(const SurfaceMesh& surface, double diagonal, double cell_size,
                   double unscaled_facet_distance, unsigned int seed);

}  // namespace

double estimated_tetrahedra(const SurfaceMesh& surface, double cell_size) {
  const double volume = std::abs(signed_volume(surface)), area = surface_area(surface);
  return 5 * volume / (cell_size * cell_size * cell_size) + 2 * area / (cell_size * cell_size);
}

double tetrahedra_limit() {
  return std::min(kMaxTetrahedra, std::floor(static_cast<double>(max_reader_memory()) /
                                             kTetMeshBytesPerTetrahedron));
}

double default_cell_size(const SurfaceMesh& surface) {
  return bounding_box(surface).diagonal() / 70.0;
}

TetMesh tetrahedralize(const SurfaceMesh& surface, const TetOptions& options) {
  if (surface.faces.empty()) throw InputError("tetrahedralize: the surface has no faces");
  const double cell_size = options.cell_size > 0 ? options.cell_size : default_cell_size(surface);
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw InputError("tetrahedralize: " + options.cell_size_name + " must be a positive number");
  const double diagonal = bounding_box(surface).diagonal();
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    throw InputError("tetrahedralize: the surface has no extent (all its vertices coincide)");
  require_within_limit(surface, cell_size, options.cell_size_name);
  const double facet_distance =
      options.facet_distance > 0 ? options.facet_distance : cell_size / 8.0;

  // The mesh depends on the surface, the sizes, the seed and the mesher's version alone.
  ContentHash key;
  key.add("tet mesh").add_value(kTetMeshCacheVersion).add(CGAL_VERSION_STR);
  add_to_hash(key, surface);
  key.add_value(cell_size).add_value(facet_distance).add_value(options.seed);
  return cached<TetMesh>(
      "tetmesh", key.hex(),
      [&] { return mesh_solid(surface, diagonal, cell_size, facet_distance, options.seed); },
      [](const TetMesh& mesh, ByteWriter& out) { write_tet_mesh(out, mesh); },
      [](ByteReader& in) { return read_tet_mesh(in); });
}

namespace {

TetMesh mesh_solid(const SurfaceMesh& surface, double diagonal, double cell_size,
                   double unscaled_facet_distance, unsigned int seed) {
  const double scale = meshing_scale(diagonal);
  SurfaceMesh scaled = surface;
  for (Vec3& v : scaled.vertices) v *= scale;
  const double scaled_cell = cell_size * scale;
  const double facet_distance = unscaled_facet_distance * scale;

  // Mesh_3 seeds its surface from rays through the whole domain and can miss a small separate
  // component: separate components that do not nest are meshed one by one.
  const std::vector<SurfaceMesh> parts = components(scaled);
  TetMesh result;
  if (parts.size() <= 1 || nested(parts)) {
    result = mesh_domain(scaled, scaled_cell, facet_distance, seed);
  } else {
    for (const SurfaceMesh& part : parts) {
      const TetMesh piece = mesh_domain(part, scaled_cell, facet_distance, seed);
      const int offset = static_cast<int>(result.vertices.size());
      result.vertices.insert(result.vertices.end(), piece.vertices.begin(), piece.vertices.end());
      result.on_boundary.insert(result.on_boundary.end(), piece.on_boundary.begin(),
                                piece.on_boundary.end());
      for (const auto& t : piece.tets)
        result.tets.push_back({t[0] + offset, t[1] + offset, t[2] + offset, t[3] + offset});
      for (const auto& f : piece.boundary_faces)
        result.boundary_faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    }
  }
  if (result.tets.empty())
    throw InputError("tetrahedralize: the mesher produced no tetrahedra (is the surface closed?)");
  for (Vec3& v : result.vertices) v /= scale;
  return result;
}

}  // namespace

double signed_tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

std::vector<std::array<int, 3>> exposed_faces(const TetMesh& mesh) {
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;  // sorted -> count, face
  for (auto t : mesh.tets) {
    if (signed_tet_volume(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]],
                          mesh.vertices[t[3]]) < 0)
      std::swap(t[2], t[3]);
    const std::array<std::array<int, 3>, 4> outward = {
        {{t[1], t[2], t[3]}, {t[0], t[1], t[3]}, {t[0], t[3], t[2]}, {t[0], t[2], t[1]}}};
    for (const auto& f : outward) {
      std::array<int, 3> key = f;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = f;
    }
  }
  std::vector<std::array<int, 3>> result;
  for (const auto& [key, entry] : faces)
    if (entry.first == 1) result.push_back(entry.second);
  return result;
}

SurfaceMesh boundary_surface(const TetMesh& mesh) {
  SurfaceMesh surface;
  std::vector<int> index(mesh.vertices.size(), -1);
  const std::vector<std::array<int, 3>> faces =
      mesh.boundary_faces.empty() ? exposed_faces(mesh) : mesh.boundary_faces;
  surface.faces.reserve(faces.size());
  for (const auto& face : faces) {
    std::array<int, 3> f;
    for (int k = 0; k < 3; ++k) {
      int& id = index[face[k]];
      if (id < 0) {
        id = int(surface.vertices.size());
        surface.vertices.push_back(mesh.vertices[face[k]]);
      }
      f[k] = id;
    }
    surface.faces.push_back(f);
  }
  return surface;
}

void write_tetgen(const TetMesh& mesh, const std::string& stem) {
  std::ostringstream node;
  node << std::setprecision(17);
  node << mesh.vertices.size() << " 3 0 1\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    node << i << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << ' '
         << (i < mesh.on_boundary.size() && mesh.on_boundary[i] ? 1 : 0) << '\n';
  }
  std::ostringstream ele;
  ele << mesh.tets.size() << " 4 0\n";
  for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
    const auto& t = mesh.tets[i];
    ele << i << ' ' << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
  }
  write_file_atomic(stem + ".node", node.str());
  write_file_atomic(stem + ".ele", ele.str());
}

}  // namespace cagebench
