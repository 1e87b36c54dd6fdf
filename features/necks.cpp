#include "cagebench/features/necks.hpp"
#include "cagebench/features/tet_widths.hpp"

#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/rooted_forest.hpp"

#include "cagebench/base/content_store.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/geometry/union_find.hpp"
#include "cagebench/mesh/cache_codec.hpp"
#include "cagebench/mesh/check.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>

namespace cagebench {
namespace {

// The versions of the fields find_necks keeps in the content store, in their keys: bumped when
// the same tet mesh gives other values.
constexpr std::uint32_t kDistanceFieldCacheVersion = 1;
constexpr std::uint32_t kTetWidthsCacheVersion = 1;

// Removes interior points where the path turns back (by more than a right angle), until none is
// left: the climbs and the centring can leave such zig-zags.
void drop_fold_backs(Polyline& path) {
  bool changed = true;
  while (changed && path.size() > 2) {
    changed = false;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      if ((path[i + 1] - path[i]).dot(path[i] - path[i - 1]) <= 0) {
        path.erase(path.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
  }
}

// Moves the interior points of `path` whose distance to the surface is below `limit` across the
// path (perpendicular to its local direction), each step away from the nearest surface point
// (first `first_step` long, at most a quarter of the distance) and only when the distance grows;
// failed steps are halved until they fall below `tolerance`. This centres the part of a
// mesh-edge path that runs through a narrow part, so that its smallest distance approaches the
// narrow part's inscribed radius instead of that of the mesh vertices there.
void centre_path(Polyline& path, const SurfaceQueries& surface, double limit, double tolerance,
                 double first_step) {
  const std::size_t n = path.size();
  if (n < 3) return;
  std::vector<double> step(n, 0.0), value(n);
  std::vector<Vec3> near(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    near[i] = surface.closest_point(path[i]);
    value[i] = (path[i] - near[i]).norm();
    if (value[i] < limit) step[i] = std::min(first_step, 0.25 * value[i]);
  }
  for (int sweep = 0; sweep < 60; ++sweep) {
    bool active = false;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (step[i] <= tolerance) continue;
      active = true;
      const Vec3 tangent = (path[i + 1] - path[i - 1]).normalized();
      const Vec3 away = path[i] - near[i];
      const Vec3 across = away - away.dot(tangent) * tangent;
      if (across.norm() < 1e-12 * (1 + away.norm())) {
        step[i] = 0;
        continue;
      }
      const Vec3 q = path[i] + std::min(step[i], 0.25 * value[i]) * across.normalized();
      const Vec3 q_near = surface.closest_point(q);
      const double dq = (q - q_near).norm();
      if (dq > value[i]) {
        path[i] = q;
        near[i] = q_near;
        value[i] = dq;
      } else {
        step[i] *= 0.5;
      }
    }
    if (!active) break;
  }
}

// An integer image of v that sorts in decreasing v (-0 and 0 alike).
std::uint64_t descending_key(double v) {
  if (v == 0) v = 0;  // -0 sorts with 0
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  // Increasing integers for increasing doubles: flip all bits of negatives, the sign of others.
  const std::uint64_t ascending = (bits >> 63) ? ~bits : bits | (std::uint64_t{1} << 63);
  return ~ascending;
}

bool more_cageable(const Neck& a, const Neck& b) {
  if (a.d != b.d) return a.d > b.d;
  return a.d - a.epsilon > b.d - b.epsilon;
}

}  // namespace

SuperlevelFiltration superlevel_filtration(std::size_t vertex_count,
                                           const std::vector<std::array<int, 4>>& tets,
                                           const std::vector<double>& value) {
  // Each tet's six edges in a fixed order; an edge shared by several tets is listed once per tet
  // (the union-find pass skips the repeats).
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<std::array<int, 2>> edges;
  edges.reserve(6 * tets.size());
  for (const auto& t : tets)
    for (const auto& e : kEdges) edges.push_back({t[e[0]], t[e[1]]});
  return superlevel_filtration(vertex_count, edges, value);
}

SuperlevelFiltration superlevel_filtration(std::size_t vertex_count,
                                           const std::vector<std::array<int, 2>>& edges,
                                           const std::vector<double>& value) {
  if (value.size() != vertex_count)
    throw std::invalid_argument("superlevel_filtration: one value per vertex needed");
  const int n = static_cast<int>(vertex_count);
  // Vertices in decreasing value, ties by index: order[rank] = vertex, position[vertex] = rank.
  // The sort runs on (key, vertex) records, the key an order-reversing integer image of the
  // value, so that the comparisons touch no other memory.
  struct Record {
    std::uint64_t key;
    int vertex;
  };
  std::vector<Record> records(vertex_count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertex_count, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v)
                        records[v] = {descending_key(value[v]), static_cast<int>(v)};
                    });
  tbb::parallel_sort(records.begin(), records.end(), [](const Record& a, const Record& b) {
    return a.key < b.key || (a.key == b.key && a.vertex < b.vertex);
  });
  std::vector<int> order(vertex_count);
  std::vector<int> position(vertex_count);
  for (int r = 0; r < n; ++r) {
    order[r] = records[r].vertex;
    position[order[r]] = r;
  }
  records = {};

  // Each edge is stored at the rank of its later end (when it enters the filtration), pointing
  // to its earlier end. A repeated edge is stored once per listing; the union-find pass skips
  // the repeats.
  std::vector<int> offset(vertex_count + 1, 0);
  for (const auto& e : edges) {
    const int a = position[e[0]], b = position[e[1]];
    if (a != b) ++offset[std::max(a, b) + 1];
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  std::vector<int> earlier(offset.back());
  for (const auto& e : edges) {
    const int a = position[e[0]], b = position[e[1]];
    if (a != b) earlier[fill[std::max(a, b)]++] = std::min(a, b);
  }
  fill = {};

  // Union-find over ranks; elder[root] is the rank of the deepest vertex of the component. At
  // its own rank r, vertex r is still alone, so its root is tracked rather than searched for.
  SuperlevelFiltration result;
  result.forest.reserve(vertex_count);
  UnionFind sets(vertex_count);
  std::vector<int> elder(vertex_count);
  std::iota(elder.begin(), elder.end(), 0);
  std::vector<int> seen_at(vertex_count, -1);  // the rank whose edge to this vertex came last
  for (int r = 0; r < n; ++r) {
    int root_v = r;
    for (int k = offset[r]; k < offset[r + 1]; ++k) {
      const int u = earlier[k];
      if (seen_at[u] == r) continue;  // a repeat of an edge of this rank
      seen_at[u] = r;
      const int root_u = static_cast<int>(sets.find(u));
      if (root_u == root_v) continue;
      result.forest.push_back({order[u], order[r]});
      const int older = std::min(elder[root_u], elder[root_v]);
      const int younger = std::max(elder[root_u], elder[root_v]);
      const int vertex = order[younger];
      if (younger != r && value[vertex] != value[order[r]]) {
        result.pairs.push_back({vertex, order[r], order[older], value[vertex], value[order[r]]});
      }
      root_v = static_cast<int>(sets.unite_roots(root_u, root_v));
      elder[root_v] = older;
    }
  }
  for (int r = 0; r < n; ++r) {
    if (sets.find(r) == static_cast<std::size_t>(r))
      result.essential.push_back({order[elder[r]], -1, -1, value[order[elder[r]]], 0});
  }
  std::sort(result.essential.begin(), result.essential.end(),
            [](const PersistencePair& a, const PersistencePair& b) {
              return a.birth > b.birth || (a.birth == b.birth && a.birth_vertex < b.birth_vertex);
            });
  return result;
}

namespace {

// find_necks of a tet mesh, with the tet widths when known (null: computed when needed).
NeckReport find_necks_with(const TetMesh& mesh, const std::vector<double>& distance,
                           const NeckOptions& options, const SurfaceQueries* surface,
                           const StageListener& listener, const TetWidths* widths) {
  if (distance.size() != mesh.vertices.size())
    throw std::invalid_argument("find_necks: one distance per tet-mesh vertex needed");
  const StageScope stage(listener, Stage::kNeckSearch);
  NeckReport report;
  report.tet_vertices = mesh.vertices.size();
  report.tets = mesh.tets.size();
  report.surface_vertices = static_cast<std::size_t>(
      std::count(mesh.on_boundary.begin(), mesh.on_boundary.end(), char{1}));
  report.max_distance = distance.empty() ? 0 : *std::max_element(distance.begin(), distance.end());
  report.min_d = options.min_d >= 0 ? options.min_d : 0.25 * report.max_distance;

  const SuperlevelFiltration filtration =
      superlevel_filtration(mesh.vertices.size(), mesh.tets, distance);
  report.persistence_pairs = filtration.pairs.size();

  std::vector<const PersistencePair*> kept;
  for (const PersistencePair& pair : filtration.pairs) {
    if (pair.birth >= report.min_d &&
        pair.birth - pair.death >= options.min_relative_persistence * pair.birth)
      kept.push_back(&pair);
  }
  report.candidates = kept.size();

  struct Found {
    Neck neck;
    NeckDetail detail;
  };
  std::vector<Found> found;
  if (!kept.empty()) {
    const RootedForest forest(mesh.vertices.size(), filtration.forest, "necks");
    // Each candidate is refined on its own (in parallel; the results keep the candidates' order).
    std::vector<Found> refined_candidates(kept.size());
    std::vector<char> valid(kept.size(), 0);
    tbb::parallel_for(std::size_t{0}, kept.size(), [&](std::size_t index) {
      const PersistencePair* pair = kept[index];
      Found& f = refined_candidates[index];
      f.detail.merge_level = pair->death;
      f.detail.merge_point = mesh.vertices[pair->death_vertex];
      f.detail.birth_vertex = pair->birth_vertex;
      f.detail.elder_vertex = pair->elder_vertex;
      f.detail.death_vertex = pair->death_vertex;
      const std::vector<int> vertices = forest.path(pair->birth_vertex, pair->elder_vertex);
      Polyline path;
      path.reserve(vertices.size());
      for (int v : vertices) path.push_back(mesh.vertices[v]);
      Neck& neck = f.neck;
      neck.persistence = pair->birth - pair->death;
      if (surface) {
        const Polyline edge_path = path;  // along tet edges: always an embedding
        // The mesh's edge length along the path: vertices sit within about one edge of the
        // local maxima and of the narrow part's axis, so the refinement starts with steps of it.
        double spacing = 0;
        for (std::size_t k = 1; k < path.size(); ++k) spacing += (path[k] - path[k - 1]).norm();
        spacing /= std::max<std::size_t>(1, path.size() - 1);
        if (options.refine_ends) {
          const double tolerance = 5e-3 * pair->birth;
          const Polyline head = surface->climb(path.front(), tolerance, spacing);
          const Polyline tail = surface->climb(path.back(), tolerance, spacing);
          Polyline refined(head.rbegin(), head.rend() - 1);
          refined.insert(refined.end(), path.begin(), path.end());
          refined.insert(refined.end(), tail.begin() + 1, tail.end());
          path = std::move(refined);
        }
        centre_path(path, *surface, pair->death + 0.5 * (pair->birth - pair->death),
                    5e-3 * pair->death, spacing);
        // Definition 14 needs an embedding: refinement can fold the path back on itself.
        if (!is_simple_path(path)) {
          drop_fold_backs(path);
          if (!is_simple_path(path)) path = edge_path;
        }
        neck.d = std::min(surface->distance(path.front()), surface->distance(path.back()));
        neck.epsilon = surface->min_distance_along(path);
      } else {
        neck.d = std::min(distance[pair->birth_vertex], distance[pair->elder_vertex]);
        double lowest = neck.d;
        for (int v : vertices) lowest = std::min(lowest, distance[v]);
        neck.epsilon = lowest;  // the merge level: the forest path is maximin
      }
      neck.path = std::move(path);
      valid[index] = neck.d >= report.min_d && neck.d > neck.epsilon;
    });
    for (std::size_t i = 0; i < kept.size(); ++i)
      if (valid[i]) found.push_back(std::move(refined_candidates[i]));
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const Found& a, const Found& b) { return more_cageable(a.neck, b.neck); });
  // Near-duplicates: merging where the other merges and joining the same two wide parts.
  auto same_ends = [](const Neck& a, const Neck& b) {
    const double r = std::min(a.d, b.d);
    const Vec3 &a0 = a.path.front(), &a1 = a.path.back(), &b0 = b.path.front(), &b1 = b.path.back();
    return ((a0 - b0).norm() <= r && (a1 - b1).norm() <= r) ||
           ((a0 - b1).norm() <= r && (a1 - b0).norm() <= r);
  };
  for (const Found& f : found) {
    bool duplicate = false;
    for (std::size_t i = 0; i < report.necks.size() && !duplicate; ++i) {
      const double reach = std::max(report.necks[i].epsilon, f.neck.epsilon);
      duplicate = (report.details[i].merge_point - f.detail.merge_point).norm() <= reach &&
                  same_ends(report.necks[i], f.neck);
    }
    if (duplicate) continue;
    report.necks.push_back(f.neck);
    report.details.push_back(f.detail);
  }
  if (surface && options.disc_ends) {
    DiscNeckSearch discs = widths ? find_disc_ended_necks(mesh, *surface, options, *widths)
                                  : find_disc_ended_necks(mesh, *surface, options);
    report.disc_candidates = discs.candidates;
    const std::size_t ball_ended = report.necks.size();
    for (std::size_t k = 0; k < discs.necks.size(); ++k) {
      // A neck between the wide parts an earlier neck joins already.
      bool duplicate = false;
      for (std::size_t i = 0; i < ball_ended && !duplicate; ++i)
        duplicate = same_ends(report.necks[i], discs.necks[k]);
      if (duplicate) continue;
      report.necks.push_back(std::move(discs.necks[k]));
      report.details.push_back(discs.details[k]);
    }
  }
  return report;
}

}  // namespace

NeckReport find_necks(const TetMesh& mesh, const std::vector<double>& distance,
                      const NeckOptions& options, const SurfaceQueries* surface,
                      const StageListener& listener) {
  return find_necks_with(mesh, distance, options, surface, listener, nullptr);
}

NeckReport find_necks(const TetMesh& mesh, const std::vector<double>& distance,
                      const NeckOptions& options, const SurfaceQueries* surface,
                      const StageListener& listener, const TetWidths& widths) {
  return find_necks_with(mesh, distance, options, surface, listener, &widths);
}

NeckReport find_necks(const SurfaceMesh& surface, const NeckOptions& options,
                      const StageListener& listener) {
  require_solid_surface(analyze_mesh(surface), "neck detection input");
  TetOptions tet = options.tet;
  if (tet.cell_size <= 0) tet.cell_size = default_cell_size(surface);

  const TetMesh mesh = [&] {
    const StageScope stage(listener, Stage::kTetrahedralisation);
    return tetrahedralize(surface, tet);
  }();

  // Distances to the tet mesh's own boundary (the paper's dO): 0 at its vertices, and a third of
  // the triangles of a typical input surface to search.
  std::optional<StageScope> distance_stage(std::in_place, listener, Stage::kDistanceField);
  const SurfaceQueries distance_to_surface(boundary_surface(mesh));
  // Both fields are functions of the tet mesh alone (its boundary is the surface measured to).
  ContentHash mesh_hash;
  add_to_hash(mesh_hash, mesh);
  const std::string mesh_key = mesh_hash.hex();
  auto field_key = [&](std::string_view name, std::uint32_t version) {
    ContentHash key;
    key.add(name).add_value(version).add(mesh_key);
    return key.hex();
  };
  const std::vector<double> distance = cached<std::vector<double>>(
      "distance", field_key("distance field", kDistanceFieldCacheVersion),
      [&] { return distance_field(mesh, distance_to_surface); },
      [](const std::vector<double>& values, ByteWriter& out) { out.vector(values); },
      [&](ByteReader& in) {
        std::vector<double> values = in.vector<double>();
        if (values.size() != mesh.vertices.size()) throw MalformedBytes("not one per vertex");
        return values;
      });
  distance_stage.reset();

  // The tet widths belong to the neck search's stage, which the search itself then reports to
  // no one.
  const StageScope search_stage(listener, Stage::kNeckSearch);
  std::optional<TetWidths> widths;
  if (options.disc_ends) {
    widths = cached<TetWidths>(
        "tetwidths", field_key("tet widths", kTetWidthsCacheVersion),
        [&] { return tet_widths(mesh, distance_to_surface); },
        [](const TetWidths& w, ByteWriter& out) {
          out.vector(w.d);
          out.vector(w.r);
          write_points(out, w.normal);
        },
        [&](ByteReader& in) {
          TetWidths w;
          w.d = in.vector<double>();
          w.r = in.vector<double>();
          w.normal = read_points(in);
          const std::size_t n = mesh.tets.size();
          if (w.d.size() != n || w.r.size() != n || w.normal.size() != n)
            throw MalformedBytes("not one per tetrahedron");
          return w;
        });
  }

  NeckReport report = find_necks_with(mesh, distance, options, &distance_to_surface, {},
                                      widths ? &*widths : nullptr);
  report.cell_size = tet.cell_size;
  return report;
}

}  // namespace cagebench
