#include "cagebench/mesh/repair.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/surface_sampling.hpp"
#include "cagebench/geometry/triangle_bvh.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/child_process.hpp"
#include "cagebench/mesh/wrap.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

namespace cagebench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using CgalMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

constexpr std::size_t kDeviationSamples = 20000;
constexpr int kWrapAttempts = 3;
constexpr int kChildSeconds = 120;  // the most an isolated CGAL routine may take

// Every vertex and `count` points spread by area over the faces, from a fixed seed.
std::vector<Vec3> surface_samples(const SurfaceMesh& mesh, std::size_t count) {
  std::vector<Vec3> samples = mesh.vertices;
  const std::vector<Vec3> spread = sample_surface(mesh, count, 0x5eed);
  samples.insert(samples.end(), spread.begin(), spread.end());
  return samples;
}

bool is_solid(const SurfaceMesh& mesh) {
  return !mesh.faces.empty() && is_solid_surface(analyze_mesh(mesh));
}

struct HoleFilling {
  SurfaceMesh mesh;          // stitched, holes filled
  std::size_t stitched = 0;  // border edge pairs stitched
  std::size_t filled = 0;
  double largest_filled = 0;  // across: the longest side of its boundary's bounding box
  double filled_area = 0;     // of the patches
  double area = 0;            // of the whole surface, patches included
  std::size_t unfilled = 0;   // holes CGAL could not triangulate
};

// Builds a halfedge mesh from the soup (non-manifold vertices duplicated), stitches matching
// borders and fills each hole with a refined triangulation.
HoleFilling stitch_and_fill(const SurfaceMesh& mesh) {
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces)
    polygons.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                        static_cast<std::size_t>(f[2])});
  PMP::orient_polygon_soup(points, polygons);
  CgalMesh cgal;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, cgal);

  HoleFilling out;
  out.stitched = PMP::stitch_borders(cgal);
  std::vector<CgalMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(cgal, std::back_inserter(borders));
  for (auto h : borders) {
    CGAL::Bbox_3 box;
    for (auto e : CGAL::halfedges_around_face(h, cgal)) box += cgal.point(cgal.target(e)).bbox();
    const double across =
        std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
    std::vector<CgalMesh::Face_index> patch;
    std::vector<CgalMesh::Vertex_index> added;
    PMP::triangulate_and_refine_hole(cgal, h, std::back_inserter(patch), std::back_inserter(added));
    if (patch.empty()) {
      ++out.unfilled;
      continue;
    }
    ++out.filled;
    out.largest_filled = std::max(out.largest_filled, across);
    for (auto f : patch) out.filled_area += PMP::face_area(f, cgal);
  }
  cgal.collect_garbage();
  out.area = PMP::area(cgal);
  out.mesh = from_cgal(cgal, "hole filling");
  return out;
}

using ExactMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;

ExactMesh to_exact(const SurfaceMesh& mesh) {
  ExactMesh out;
  std::vector<ExactMesh::Vertex_index> index;
  index.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) index.push_back(out.add_vertex({p.x(), p.y(), p.z()}));
  for (const auto& f : mesh.faces) out.add_face(index[f[0]], index[f[1]], index[f[2]]);
  return out;
}

// The exact mesh rounded to doubles, faces made degenerate by the rounding collapsed.
SurfaceMesh rounded(const ExactMesh& exact, const std::string& what) {
  CgalMesh out;
  std::map<ExactMesh::Vertex_index, CgalMesh::Vertex_index> index;
  for (auto v : exact.vertices()) {
    const auto& p = exact.point(v);
    index[v] = out.add_vertex(
        Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  }
  for (auto f : exact.faces()) {
    std::vector<CgalMesh::Vertex_index> corners;
    for (auto v : CGAL::vertices_around_face(exact.halfedge(f), exact)) corners.push_back(index[v]);
    out.add_face(corners);
  }
  PMP::remove_degenerate_faces(out);
  out.collect_garbage();
  return from_cgal(out, what);
}

// The union of closed shells by corefinement, in exact arithmetic (inexact constructions leave
// degenerate and crossing faces where the shells meet), rounded to doubles; nothing when CGAL
// cannot give it.
std::optional<SurfaceMesh> union_of_shells(const std::vector<SurfaceMesh>& shells) {
  try {
    ExactMesh result = to_exact(shells.front());
    for (std::size_t i = 1; i < shells.size(); ++i) {
      ExactMesh next = to_exact(shells[i]);
      ExactMesh joined;
      if (!PMP::corefine_and_compute_union(result, next, joined)) return std::nullopt;
      result = std::move(joined);
    }
    return rounded(result, "union of shells");
  } catch (const std::exception&) {
    return std::nullopt;  // CGAL refuses inputs it cannot corefine
  }
}

// The outer surface of a self-intersecting closed mesh: its faces cut along the intersections
// and the inner parts dropped (CGAL's experimental autorefinement, exact), or nothing when CGAL
// cannot give it.
std::optional<SurfaceMesh> outer_surface(const SurfaceMesh& mesh) {
  // CGAL 5.5's autorefinement is experimental and crashes on some inputs: it runs apart.
  return compute_in_child_process(
      [&]() -> std::optional<SurfaceMesh> {
        ExactMesh exact = to_exact(mesh);
        if (!PMP::experimental::autorefine_and_remove_self_intersections(exact))
          return std::nullopt;
        return rounded(exact, "autorefinement");
      },
      kChildSeconds);
}

// The mesh with its self-intersecting faces remeshed locally (smoothing or refilling the patches
// around them, CGAL's experimental remove_self_intersections), or nothing when that fails.
std::optional<SurfaceMesh> without_self_intersections(const SurfaceMesh& mesh) {
  try {
    std::size_t rejected = 0;
    CgalMesh cgal = to_cgal<CgalMesh>(mesh, &rejected);
    if (rejected) return std::nullopt;
    if (!PMP::experimental::remove_self_intersections(cgal)) return std::nullopt;
    cgal.collect_garbage();
    return from_cgal(cgal, "self-intersection removal");
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The thickness of the object's thinnest parts: the 5th percentile, over points spread by area,
// of the distance along the inward normal to the next surface crossing.
double thin_part_thickness(const SurfaceMesh& mesh, double diagonal) {
  std::size_t rejected = 0;
  const CgalMesh cgal = to_cgal<CgalMesh>(mesh, &rejected);
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<CgalMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const Tree tree(faces(cgal).first, faces(cgal).second, cgal);
  std::vector<double> depths;
  const std::size_t stride = std::max<std::size_t>(1, mesh.faces.size() / 4000);
  for (std::size_t f = 0; f < mesh.faces.size(); f += stride) {
    const Vec3& a = mesh.vertices[mesh.faces[f][0]];
    const Vec3& b = mesh.vertices[mesh.faces[f][1]];
    const Vec3& c = mesh.vertices[mesh.faces[f][2]];
    const Vec3 normal = (b - a).cross(c - a);
    if (!(normal.norm() > 0)) continue;
    const Vec3 inward = -normal.normalized();
    const Vec3 start = (a + b + c) / 3 + 1e-7 * diagonal * inward;
    const Kernel::Ray_3 ray(Point(start.x(), start.y(), start.z()),
                            Kernel::Vector_3(inward.x(), inward.y(), inward.z()));
    const auto hit = tree.first_intersection(ray);
    if (!hit) continue;
    if (const Point* p = boost::get<Point>(&hit->first))
      depths.push_back(std::sqrt(CGAL::squared_distance(*p, ray.source())));
  }
  if (depths.empty()) return diagonal;
  const std::size_t k = depths.size() / 20;
  std::nth_element(depths.begin(), depths.begin() + static_cast<long>(k), depths.end());
  return depths[k];
}

}  // namespace

SurfaceDeviation surface_deviation(const SurfaceMesh& reference, const SurfaceMesh& solid) {
  SurfaceDeviation deviation;
  if (reference.faces.empty() || solid.faces.empty()) return deviation;
  const TriangleBvh reference_tree(reference);
  double farthest = 0;
  for (const Vec3& p : surface_samples(solid, kDeviationSamples))
    farthest = std::max(farthest, reference_tree.nearest(p).squared_distance);
  const SurfaceQueries solid_queries(solid);
  const std::vector<Vec3> samples = surface_samples(reference, kDeviationSamples);
  const std::vector<double> distances = solid_queries.distances(samples);
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (distances[i] * distances[i] > farthest && !solid_queries.contains(samples[i]))
      farthest = distances[i] * distances[i];
  deviation.hausdorff = std::sqrt(farthest);
  const double diagonal = bounding_box(reference).diagonal();
  deviation.relative = diagonal > 0 ? deviation.hausdorff / diagonal : 0;
  return deviation;
}

SolidRepair repair_to_solid(const SurfaceMesh& input, const SolidRepairOptions& options,
                            const std::string& what) {
  if (input.faces.empty()) throw InputError(what + ": the mesh has no faces");
  SolidRepair repair;
  const double diagonal = bounding_box(input).diagonal();
  if (!(diagonal > 0)) throw InputError(what + ": the mesh has no extent");
  const MeshReport input_report = analyze_mesh(input);
  if (!options.clean_always && is_solid_surface(input_report)) {
    repair.mesh = input;
    return repair;
  }

  // A closed manifold surface keeps its coincident vertices apart: merging them would pinch it.
  RepairOptions cleaning;
  cleaning.merge = !(input_report.closed && input_report.manifold);
  SurfaceMesh mesh = repair_mesh(input, cleaning, &repair.cleaning);
  repair.steps = repair.cleaning.changes;
  if (mesh.faces.empty()) throw InputError(what + ": every face is degenerate");
  SurfaceMesh reference = mesh;  // the input, cleaned, and later with its holes filled
  MeshReport report = analyze_mesh(mesh);

  if (!report.closed || !report.manifold) {
    const HoleFilling filling = stitch_and_fill(mesh);
    if (filling.stitched)
      repair.steps.push_back("stitched " + count_text(filling.stitched, "pair") +
                             " of border edges");
    if (filling.unfilled)
      throw InputError(what + ": open, with " + count_text(filling.unfilled, "hole") +
                       " that cannot be filled (their borders cross or fold over)");
    const double filled_fraction = filling.area > 0 ? filling.filled_area / filling.area : 0;
    if (filled_fraction > options.max_filled_area)
      throw InputError(what + ": open: filling its " + count_text(filling.filled, "hole") +
                       " would make " + percent_text(filled_fraction, 2) +
                       " of the surface (more than " + percent_text(options.max_filled_area, 2) +
                       "), so the mesh is one side of an object, not the surface of a solid");
    if (filling.filled)
      repair.steps.push_back("filled " + count_text(filling.filled, "hole") + " (the widest " +
                             number_text(filling.largest_filled, 3) + " across, " +
                             percent_text(filling.largest_filled / diagonal, 2) +
                             " of the diagonal; the patches make " +
                             percent_text(filled_fraction, 2) + " of the surface)");
    // Orienting only: merging identical positions again would pinch what the soup split apart.
    RepairOptions orient_only;
    orient_only.merge = false;
    mesh = repair_mesh(filling.mesh, orient_only);
    reference = mesh;
    report = analyze_mesh(mesh);
  }

  if (!is_solid_surface(report) && report.closed && report.manifold) {
    std::vector<SurfaceMesh> shells = split_components(mesh);
    const bool shells_solid =
        shells.size() > 1 &&
        std::all_of(shells.begin(), shells.end(), [](const SurfaceMesh& s) { return is_solid(s); });
    if (shells_solid) {
      auto joined = union_of_shells(shells);
      if (joined && is_solid(*joined)) {
        repair.steps.push_back("joined " + count_text(shells.size(), "overlapping shell") +
                               " into one (union)");
        mesh = std::move(*joined);
        report = analyze_mesh(mesh);
      }
    }
  }

  if (!is_solid_surface(report) && report.closed && report.manifold && report.self_intersecting) {
    auto outer = outer_surface(mesh);
    if (outer && is_solid(*outer)) {
      repair.steps.push_back(
          "cut the faces along their self-intersections and kept the outer surface");
      mesh = std::move(*outer);
      report = analyze_mesh(mesh);
    } else if (auto local = without_self_intersections(mesh); local && is_solid(*local)) {
      if (surface_deviation(reference, *local).relative <= options.tolerance) {
        repair.steps.push_back("remeshed the faces around the self-intersections");
        mesh = std::move(*local);
        report = analyze_mesh(mesh);
      }
    }
  }

  if (is_solid_surface(report)) {
    repair.mesh = std::move(mesh);
    repair.deviation = surface_deviation(reference, repair.mesh);
  } else {
    const double thickness = thin_part_thickness(mesh, diagonal);
    double alpha = std::clamp(thickness / 2, diagonal / 200, diagonal / 40);
    for (int attempt = 0;; ++attempt) {
      SurfaceMesh wrapped = alpha_wrap(mesh, alpha, alpha / 30);
      if (!is_solid(wrapped))
        throw std::logic_error(what + ": the alpha wrap did not give a solid surface");
      const SurfaceDeviation deviation = surface_deviation(reference, wrapped);
      // Halving alpha about halves the deviation: stop when the attempts left cannot reach it.
      const int attempts_left = kWrapAttempts - 1 - attempt;
      if (deviation.relative <= options.tolerance ||
          deviation.relative > options.tolerance * std::ldexp(1.0, attempts_left + 1)) {
        repair.steps.push_back("wrapped the surface (alpha wrap, alpha " + number_text(alpha, 3) +
                               ", offset " + number_text(alpha / 30, 3) +
                               ") to resolve its self-intersections and overlaps");
        repair.mesh = std::move(wrapped);
        repair.deviation = deviation;
        repair.wrapped = true;
        break;
      }
      alpha /= 2;
    }
  }
  if (repair.deviation.relative > options.tolerance)
    throw InputError(
        what + ": the repair moves the surface by " + number_text(repair.deviation.hausdorff, 3) +
        " (" + percent_text(repair.deviation.relative, 2) +
        " of the diagonal), more than the repair tolerance " + percent_text(options.tolerance, 2) +
        " (--repair-tolerance, scene key " + "repair_tolerance)");
  return repair;
}

}  // namespace cagebench
