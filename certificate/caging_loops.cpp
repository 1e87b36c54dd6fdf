#include "cagebench/certificate/caging_loops.hpp"

#include "cagebench/mesh/check.hpp"

#include <limits>

namespace cagebench {
namespace {

Vec3 nearest_to_surface(const SurfaceQueries& surface, const Polyline& points) {
  Vec3 best = points.empty() ? Vec3::Zero() : points.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) {
    const double d = surface.distance(p);
    if (d < best_d) {
      best_d = d;
      best = p;
    }
  }
  return best;
}

// Area-weighted vertex normals of a closed outward surface.
std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normals(mesh.vertices.size(), Vec3::Zero());
  for (const auto& f : mesh.faces) {
    const Vec3 n = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                       .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    for (int v : f) normals[v] += n;
  }
  for (Vec3& n : normals)
    if (n.norm() > 0) n.normalize();
  return normals;
}

Loop lifted_loop(const std::vector<int>& cycle, const SurfaceMesh& mesh,
                 const std::vector<Vec3>& normals, double lift) {
  Polyline points;
  for (int v : cycle) points.push_back(mesh.vertices[v] + lift * normals[v]);
  points.push_back(points.front());
  return Loop{{points}};
}

// Straightens the loop: from each kept vertex, jumps to the farthest later vertex whose chord
// stays at least `margin` from the surface. Returns the closed shortened polyline.
Polyline straightened(const Polyline& closed, const SurfaceQueries& surface, double margin) {
  Polyline points(closed.begin(), closed.end() - 1);
  const std::size_t n = points.size();
  if (n < 4) return closed;
  Polyline out{points[0]};
  std::size_t i = 0;
  while (i < n) {
    std::size_t best = i + 1;
    for (std::size_t j = i + 2; j <= n; ++j) {
      const Vec3& b = points[j % n];
      if (surface.segment_meets_surface(points[i], b) ||
          surface.segment_distance(points[i], b) < margin)
        break;
      best = j;
    }
    if (best >= n) break;
    out.push_back(points[best]);
    i = best;
  }
  out.push_back(out.front());
  return out.size() >= 4 ? out : closed;
}

FeatureLoop grow(FeatureKind kind, const SurfaceGraph& graph, const SurfaceQueries& surface,
                 const Vec3& start, const std::function<Certificate(const Loop&)>& certify,
                 const CagingLoopOptions& options) {
  FeatureLoop result;
  result.kind = kind;
  result.certificate.feature = kind;  // also when no candidate loop is certified
  result.start = start;
  const SurfaceMesh& mesh = graph.mesh();
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const double lift = options.lift > 0 ? options.lift : 1e-4 * bounding_box(mesh).diagonal();
  std::size_t best_reasons = std::numeric_limits<std::size_t>::max();
  const SurfaceLoopResult grown = grow_caging_loop(
      graph, start,
      [&](const std::vector<int>& cycle) {
        Loop loop = lifted_loop(cycle, mesh, normals, lift);
        Certificate c = certify(loop);
        if (c.caged() || c.reasons.size() < best_reasons) {
          best_reasons = c.reasons.size();
          result.loop = std::move(loop);
          result.certificate = std::move(c);
        }
        return result.certificate.caged();
      },
      options.growth);
  result.start_vertex = grown.start_vertex;
  result.candidates = grown.candidates_tried;
  result.found = grown.found;
  if (result.found && options.shorten) {
    Loop shorter{{straightened(result.loop.tools.front(), surface, 0.5 * lift)}};
    Certificate c = certify(shorter);
    if (c.caged()) {
      result.loop = std::move(shorter);
      result.certificate = std::move(c);
    }
  }
  if (!result.loop.tools.empty()) result.length = closed_length(result.loop.tools.front());
  if (!result.found) {
    if (result.candidates == 0) {
      result.reason = "the growing region never met itself around the feature";
    } else {
      result.reason = "none of " + std::to_string(result.candidates) + " candidate loops verified";
      if (!result.certificate.reasons.empty())
        result.reason += "; the best failed: " + result.certificate.reasons.front();
    }
  }
  return result;
}

// Keeps the epsilons of the certificate's paths for the feature's later candidates (a path's
// epsilon depends on the path and the object alone, never on the loop), unless given already.
// A path outside the object keeps 0, which the certificate does not read for it.
void keep_path_epsilons(const Certificate& c, CertificateOptions& options) {
  if (!options.path_epsilons.empty()) return;
  for (const PathLinking& link : c.paths) options.path_epsilons.push_back(link.epsilon);
}

}  // namespace

Vec3 neck_loop_start(const SurfaceQueries& surface, const Neck& neck) {
  return nearest_to_surface(surface, neck.path);
}

Vec3 fork_loop_start(const SurfaceQueries& surface, const DoubleFork& fork) {
  return nearest_to_surface(surface, fork.central.empty() ? fork.p : fork.central);
}

FeatureLoop neck_caging_loop(const SurfaceGraph& graph, const SurfaceQueries& surface,
                             const Neck& neck, const CagingLoopOptions& options) {
  // The ends' discs depend on the neck (and the gap) alone: searched once, for the first
  // candidate that needs them. The path's epsilon depends on the path alone: computed once.
  CertificateOptions certificate = options.certificate;
  return grow(
      FeatureKind::kNeck, graph, surface,
      options.start ? *options.start : neck_loop_start(surface, neck),
      [&](const Loop& loop) {
        Certificate c = verify_neck(surface, loop, neck, certificate);
        for (int e = 0; e < 2; ++e)
          if (c.end_disc_searched[e]) certificate.end_discs[e] = c.end_discs[e];
        keep_path_epsilons(c, certificate);
        return c;
      },
      options);
}

FeatureLoop fork_caging_loop(const SurfaceGraph& graph, const SurfaceQueries& surface,
                             const DoubleFork& fork, const CagingLoopOptions& options) {
  // The paths' epsilons depend on the paths alone: computed for the first candidate only.
  CertificateOptions certificate = options.certificate;
  return grow(
      FeatureKind::kDoubleFork, graph, surface,
      options.start ? *options.start : fork_loop_start(surface, fork),
      [&](const Loop& loop) {
        Certificate c = verify_fork(surface, loop, fork, certificate);
        keep_path_epsilons(c, certificate);
        return c;
      },
      options);
}

}  // namespace cagebench
