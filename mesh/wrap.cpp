#include "cagebench/mesh/wrap.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/meshing_scale.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace cagebench {
double estimated_wrap_faces(const SurfaceMesh& mesh, double alpha) {
  return 1.6 * surface_area(mesh) / (alpha * alpha);
}

double wrap_faces_limit() {
  return std::min(kMaxWrapFaces,
                  std::floor(static_cast<double>(max_reader_memory()) / kWrapBytesPerFace));
}

SurfaceMesh alpha_wrap(const SurfaceMesh& mesh, double alpha, double offset,
                       const std::string& alpha_name) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  if (mesh.faces.empty()) throw InputError("alpha wrap: the mesh has no faces");
  if (!(alpha > 0) || !(offset > 0) || !std::isfinite(alpha) || !std::isfinite(offset))
    throw InputError("alpha wrap: alpha and offset must be positive numbers");
  const double diagonal = bounding_box(mesh).diagonal();
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    throw InputError("alpha wrap: the mesh has no extent (all its vertices coincide)");
  const double limit = wrap_faces_limit();
  const double estimate = estimated_wrap_faces(mesh, alpha);
  if (!(estimate <= limit)) {
    const std::string why =
        limit < kMaxWrapFaces
            ? " (what CAGEBENCH_MAX_MEMORY=" + std::to_string(max_reader_memory()) +
                  " bytes holds at " + number_text(kWrapBytesPerFace) + " bytes each)"
            : "";
    throw InputError("alpha wrap: " + alpha_name + " " + number_text(alpha) + " implies about " +
                     number_text(estimate) + " faces for this mesh, more than the limit of " +
                     number_text(limit) + why + ": use an alpha of at least " +
                     number_text(std::sqrt(1.6 * surface_area(mesh) / limit)));
  }
  const double scale = meshing_scale(diagonal);
  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices)
    points.emplace_back(v.x() * scale, v.y() * scale, v.z() * scale);
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces)
    faces.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                     static_cast<std::size_t>(f[2])});
  Mesh wrap;
  CGAL::alpha_wrap_3(points, faces, alpha * scale, offset * scale, wrap);
  SurfaceMesh result = from_cgal(wrap, "alpha wrap");
  for (Vec3& v : result.vertices) v /= scale;
  return result;
}

}  // namespace cagebench
