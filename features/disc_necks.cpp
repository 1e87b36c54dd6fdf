// Disc-ended necks (find_disc_ended_necks, features/necks.hpp): wide parts of max(d, R) over the
// tetrahedra's centroids, paths as maximin paths of d.

#include "cagebench/features/necks.hpp"
#include "cagebench/features/tet_widths.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/rooted_forest.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace cagebench {
namespace {

// The centroids' graph: tetrahedra joined across each face two of them share.
std::vector<std::array<int, 2>> face_adjacency(const std::vector<std::array<int, 4>>& tets) {
  struct Face {
    std::array<int, 3> v;
    int tet;
  };
  std::vector<Face> faces;
  faces.reserve(4 * tets.size());
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> v{};
      for (int k = 0, j = 0; k < 4; ++k)
        if (k != skip) v[j++] = tets[t][k];
      std::sort(v.begin(), v.end());
      faces.push_back({v, static_cast<int>(t)});
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.v < b.v || (a.v == b.v && a.tet < b.tet);
  });
  std::vector<std::array<int, 2>> edges;
  for (std::size_t i = 0; i + 1 < faces.size(); ++i)
    if (faces[i].v == faces[i + 1].v && faces[i].tet != faces[i + 1].tet)
      edges.push_back({faces[i].tet, faces[i + 1].tet});
  return edges;
}

// True when p lies in the wide part that holds `disc`: within its radius of the centre across
// the disc and within a quarter of the radius along its normal.
bool in_disc(const Vec3& p, const Disc& disc) {
  const Vec3 offset = p - disc.centre;
  const double along = disc.normal.dot(offset);
  const double across = (offset - along * disc.normal).norm();
  return across < disc.radius && std::abs(along) < 0.25 * disc.radius;
}

// The width w = max(d, R) at p, R the flat disc normal to the direction to the nearest surface
// point (as for the nodes).
double width_at(const SurfaceQueries& surface, const Vec3& p) {
  const SurfaceQueries::Nearest near = surface.nearest(p);
  const Vec3 away = p - near.point;
  if (!(away.norm() > 0)) return 0;
  const double r = disc_radius(surface, p, away.normalized());
  return std::max(near.distance, std::isfinite(r) ? r : 0.0);
}

// The middle (by length) of the longest run of path points whose width is below `level`; the
// first point when there is none.
Vec3 narrow_middle(const SurfaceQueries& surface, const Polyline& path, double level) {
  std::vector<char> narrow(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) narrow[i] = width_at(surface, path[i]) < level;
  std::size_t best_begin = 0, best_end = 0;
  double best_length = -1;
  for (std::size_t i = 0; i < path.size();) {
    if (!narrow[i]) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    double length = 0;
    for (; j < path.size() && narrow[j]; ++j) length += (path[j] - path[j - 1]).norm();
    if (length > best_length) {
      best_length = length;
      best_begin = i;
      best_end = j;
    }
    i = j;
  }
  double walked = 0;
  for (std::size_t k = best_begin + 1; k < best_end; ++k) {
    const double step = (path[k] - path[k - 1]).norm();
    if (step > 0 && walked + step >= best_length / 2)
      return path[k - 1] + ((best_length / 2 - walked) / step) * (path[k] - path[k - 1]);
    walked += step;
  }
  return path[best_begin];
}

// The centroid of tetrahedron t.
Vec3 tet_centroid(const TetMesh& mesh, std::size_t t) {
  const auto& v = mesh.tets[t];
  return 0.25 *
         (mesh.vertices[v[0]] + mesh.vertices[v[1]] + mesh.vertices[v[2]] + mesh.vertices[v[3]]);
}

}  // namespace

TetWidths tet_widths(const TetMesh& mesh, const SurfaceQueries& surface) {
  const std::size_t n = mesh.tets.size();
  TetWidths out;
  out.d.resize(n);
  out.r.resize(n);
  out.normal.assign(n, Vec3::UnitZ());
  if (n == 0) return out;
  surface.bvh();  // built before the threads start
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const Vec3 centre = tet_centroid(mesh, i);
                        const SurfaceQueries::Nearest near = surface.nearest(centre);
                        out.d[i] = near.distance;
                        const Vec3 away = centre - near.point;
                        if (away.norm() > 0) out.normal[i] = away.normalized();
                        out.r[i] = out.d[i] > 0 ? disc_radius(surface, centre, out.normal[i]) : 0.0;
                        if (!std::isfinite(out.r[i])) out.r[i] = 0;
                      }
                    });
  return out;
}

DiscNeckSearch find_disc_ended_necks(const TetMesh& mesh, const SurfaceQueries& surface,
                                     const NeckOptions& options) {
  return find_disc_ended_necks(mesh, surface, options, tet_widths(mesh, surface));
}

DiscNeckSearch find_disc_ended_necks(const TetMesh& mesh, const SurfaceQueries& surface,
                                     const NeckOptions& options, const TetWidths& widths) {
  DiscNeckSearch out;
  const std::size_t n = mesh.tets.size();
  if (widths.d.size() != n || widths.r.size() != n || widths.normal.size() != n)
    throw std::invalid_argument("find_disc_ended_necks: widths not one per tetrahedron");
  if (n == 0) return out;
  const std::vector<double>& d = widths.d;
  const std::vector<double>& r = widths.r;
  const std::vector<Vec3>& normal = widths.normal;
  std::vector<Vec3> centre(n);
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    centre[i] = tet_centroid(mesh, i);
    w[i] = std::max(d[i], r[i]);
  }
  const std::vector<std::array<int, 2>> edges = face_adjacency(mesh.tets);
  const SuperlevelFiltration width = superlevel_filtration(n, edges, w);
  const double max_w = *std::max_element(w.begin(), w.end());
  const double min_w = options.min_d >= 0 ? options.min_d : 0.25 * max_w;
  auto disc_like = [&](int node) { return r[node] >= options.disc_dominance * d[node]; };
  std::vector<const PersistencePair*> kept;
  // A disc blocks only loops narrower than itself, and a loop around the narrow part is at
  // least twice as wide as the narrow part: pairs that merge above half their birth width could
  // never be certified by their discs (and on a thin curved shell such pairs are the sampling's
  // noise), so the persistence asked for is at least half the birth.
  const double relative = std::max(options.min_relative_persistence, 0.5);
  for (const PersistencePair& pair : width.pairs)
    if (pair.birth >= min_w && pair.birth - pair.death >= relative * pair.birth &&
        (disc_like(pair.birth_vertex) || disc_like(pair.elder_vertex)))
      kept.push_back(&pair);
  out.candidates = kept.size();
  if (kept.empty()) return out;
  std::stable_sort(kept.begin(), kept.end(),
                   [](const PersistencePair* a, const PersistencePair* b) {
                     return a->birth - a->death > b->birth - b->death;
                   });

  // Bottleneck paths of the distance field through the same graph.
  const RootedForest forest(n, superlevel_filtration(n, edges, d).forest, "disc-ended necks");
  for (const PersistencePair* pair : kept) {
    const std::vector<int> nodes = forest.path(pair->birth_vertex, pair->elder_vertex);
    if (nodes.size() < 2) continue;
    Neck neck;
    for (int v : nodes) neck.path.push_back(centre[v]);
    if (!is_simple_path(neck.path)) continue;
    neck.d = std::min(d[nodes.front()], d[nodes.back()]);
    neck.epsilon = surface.min_distance_along(neck.path);
    neck.persistence = pair->birth - pair->death;
    if (!(neck.d > 0) || !(neck.epsilon > 0)) continue;
    NeckDetail detail;
    detail.merge_level = pair->death;
    detail.merge_point = centre[pair->death_vertex];
    detail.disc_ended = true;
    const int ends[2] = {nodes.front(), nodes.back()};
    for (int e = 0; e < 2; ++e) {
      DiscSearchOptions search;
      search.hints = {normal[ends[e]]};
      detail.end_discs[e] = largest_disc(surface, centre[ends[e]], search);
    }
    // Both ends in one wide part, or the same two wide parts as an earlier neck.
    const Vec3 ends_at[2] = {neck.path.front(), neck.path.back()};
    auto same_part = [](const Vec3& a, const Disc& a_disc, const Vec3& b, const Disc& b_disc) {
      return in_disc(a, b_disc) || in_disc(b, a_disc);
    };
    bool duplicate = same_part(ends_at[0], detail.end_discs[0], ends_at[1], detail.end_discs[1]);
    for (std::size_t i = 0; i < out.necks.size() && !duplicate; ++i) {
      const Vec3 other[2] = {out.necks[i].path.front(), out.necks[i].path.back()};
      const auto& other_discs = out.details[i].end_discs;
      for (int flip = 0; flip < 2 && !duplicate; ++flip)
        duplicate =
            same_part(ends_at[0], detail.end_discs[0], other[flip], other_discs[flip]) &&
            same_part(ends_at[1], detail.end_discs[1], other[1 - flip], other_discs[1 - flip]);
    }
    if (duplicate) continue;
    const double narrower = std::min(width_at(surface, ends_at[0]), width_at(surface, ends_at[1]));
    detail.narrow_point =
        narrow_middle(surface, neck.path, pair->death + 0.5 * (narrower - pair->death));
    out.necks.push_back(std::move(neck));
    out.details.push_back(detail);
  }
  return out;
}

}  // namespace cagebench
