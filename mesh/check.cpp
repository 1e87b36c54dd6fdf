#include "cagebench/mesh/check.hpp"

#include "cagebench/base/content_store.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/union_find.hpp"
#include "cagebench/mesh/cache_codec.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <CGAL/version.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>

namespace cagebench {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;

bool has_repeated_corner(const std::array<int, 3>& f) {
  return f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
}

P3 point(const SurfaceMesh& m, int v) {
  const Vec3& p = m.vertices[v];
  return P3(p.x(), p.y(), p.z());
}

bool is_degenerate(const SurfaceMesh& m, const std::array<int, 3>& f) {
  return has_repeated_corner(f) || CGAL::collinear(point(m, f[0]), point(m, f[1]), point(m, f[2]));
}

std::array<int, 3> sorted_corners(std::array<int, 3> f) {
  std::sort(f.begin(), f.end());
  return f;
}

// An undirected edge with the face that uses it and whether the face runs it low -> high.
struct EdgeUse {
  std::uint64_t key;
  std::uint32_t face;
  bool forward;
};

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

std::vector<EdgeUse> sorted_edge_uses(const SurfaceMesh& m) {
  std::vector<EdgeUse> uses;
  uses.reserve(m.faces.size() * 3);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& c = m.faces[f];
    if (has_repeated_corner(c)) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = c[k], b = c[(k + 1) % 3];
      uses.push_back({edge_key(a, b), static_cast<std::uint32_t>(f), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  return uses;
}

// Calls fn(first, n) for each run of the n uses of one edge starting at `first`.
template <class Fn>
void for_each_edge(const std::vector<EdgeUse>& uses, Fn fn) {
  const EdgeUse* const end = uses.data() + uses.size();
  for (const EdgeUse* first = uses.data(); first != end;) {
    const EdgeUse* last = first;
    while (last != end && last->key == first->key) ++last;
    fn(first, static_cast<std::size_t>(last - first));
    first = last;
  }
}

std::size_t count_non_manifold_vertices(const SurfaceMesh& m) {
  // Faces around a vertex form one fan when they are connected through the edges at that vertex.
  std::vector<std::vector<std::pair<int, std::uint32_t>>> corners(m.vertices.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& c = m.faces[f];
    if (has_repeated_corner(c)) continue;
    for (int k = 0; k < 3; ++k) {
      corners[c[k]].push_back({c[(k + 1) % 3], static_cast<std::uint32_t>(f)});
      corners[c[k]].push_back({c[(k + 2) % 3], static_cast<std::uint32_t>(f)});
    }
  }
  std::size_t bad = 0;
  for (auto& list : corners) {
    if (list.empty()) continue;
    std::vector<std::uint32_t> faces;
    for (auto& e : list) faces.push_back(e.second);
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    if (faces.size() <= 1) continue;
    UnionFind uf(faces.size());
    auto local = [&](std::uint32_t f) {
      return static_cast<std::size_t>(std::lower_bound(faces.begin(), faces.end(), f) -
                                      faces.begin());
    };
    std::sort(list.begin(), list.end());
    for (std::size_t i = 1; i < list.size(); ++i)
      if (list[i].first == list[i - 1].first)
        uf.unite(local(list[i].second), local(list[i - 1].second));
    const std::size_t root = uf.find(0);
    for (std::size_t i = 1; i < faces.size(); ++i)
      if (uf.find(i) != root) {
        ++bad;
        break;
      }
  }
  return bad;
}

struct SelfIntersectionFound {};

bool faces_intersect(const SurfaceMesh& m, const std::array<int, 3>& f,
                     const std::array<int, 3>& g) {
  int shared = 0;
  int fs[3], gs[3];  // corner positions of shared vertices
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[i] == g[j]) {
        fs[shared] = i;
        gs[shared] = j;
        ++shared;
      }
  const K::Triangle_3 tf(point(m, f[0]), point(m, f[1]), point(m, f[2]));
  const K::Triangle_3 tg(point(m, g[0]), point(m, g[1]), point(m, g[2]));
  if (shared == 0) return CGAL::do_intersect(tf, tg);
  if (shared == 1) {
    const int fi = fs[0], gi = gs[0];
    const K::Segment_3 f_opposite(point(m, f[(fi + 1) % 3]), point(m, f[(fi + 2) % 3]));
    const K::Segment_3 g_opposite(point(m, g[(gi + 1) % 3]), point(m, g[(gi + 2) % 3]));
    return CGAL::do_intersect(f_opposite, tg) || CGAL::do_intersect(g_opposite, tf);
  }
  if (shared == 2) {
    const int f_third = 3 - fs[0] - fs[1], g_third = 3 - gs[0] - gs[1];
    const P3 a = point(m, f[fs[0]]), b = point(m, f[fs[1]]);
    const P3 c = point(m, f[f_third]), d = point(m, g[g_third]);
    return CGAL::coplanar(a, b, c, d) && CGAL::coplanar_orientation(a, b, c, d) == CGAL::POSITIVE;
  }
  return false;  // the same face twice: counted as a duplicate
}

bool self_intersects(const SurfaceMesh& m) {
  using Box3 = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t,
                                                           CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box3> boxes;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& c = m.faces[f];
    if (is_degenerate(m, c)) continue;
    const auto bb = point(m, c[0]).bbox() + point(m, c[1]).bbox() + point(m, c[2]).bbox();
    boxes.emplace_back(bb, f);
  }
  try {
    CGAL::box_self_intersection_d<CGAL::Parallel_if_available_tag>(
        boxes.begin(), boxes.end(), [&](const Box3& a, const Box3& b) {
          if (faces_intersect(m, m.faces[a.handle()], m.faces[b.handle()]))
            throw SelfIntersectionFound{};
        });
  } catch (const SelfIntersectionFound&) {
    return true;
  }
  return false;
}

double triple(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

}  // namespace

double signed_volume(const SurfaceMesh& m) {
  double v = 0;
  for (const auto& f : m.faces) v += triple(m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]);
  return v / 6.0;
}

double surface_area(const SurfaceMesh& m) {
  double area = 0;
  for (const auto& f : m.faces)
    area += 0.5 *
            (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).norm();
  return area;
}

Box bounding_box(const SurfaceMesh& m) {
  Box box;
  if (m.vertices.empty()) return box;
  box.min = box.max = m.vertices.front();
  for (const Vec3& p : m.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

namespace {

// The reports of the meshes analysed last, by the SHA-256 of their vertices and faces: one
// object's surface is checked by its intake, by the command and by each feature search, and its
// report is a function of those bytes alone. Thread-safe.
class RecentReports {
 public:
  std::optional<MeshReport> find(const std::string& key) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [k, report] : reports_)
      if (k == key) return report;
    return std::nullopt;
  }
  void keep(std::string key, const MeshReport& report) {
    const std::lock_guard<std::mutex> lock(mutex_);
    reports_.emplace_back(std::move(key), report);
    if (reports_.size() > kKept) reports_.pop_front();
  }

 private:
  static constexpr std::size_t kKept = 8;
  mutable std::mutex mutex_;
  std::deque<std::pair<std::string, MeshReport>> reports_;
};

RecentReports recent_reports;

MeshReport compute_mesh_report(const SurfaceMesh& m);

// Raised whenever compute_mesh_report's answers change, so that stored reports of older code are
// not read.
constexpr std::uint32_t kMeshReportCacheVersion = 1;

// Reports of meshes with fewer faces are computed about as fast as an entry is read, and are not
// stored (a repair checks many intermediate meshes).
constexpr std::size_t kStoredReportMinFaces = 2000;

void write_report(const MeshReport& r, ByteWriter& out) {
  for (std::size_t n : {r.vertices, r.faces, r.components, r.boundary_edges, r.non_manifold_edges,
                        r.non_manifold_vertices, r.degenerate_faces, r.duplicate_faces,
                        r.isolated_vertices, r.duplicate_vertices})
    out.value(static_cast<std::uint64_t>(n));
  for (bool b : {r.closed, r.manifold, r.consistently_oriented, r.self_intersecting, r.outward})
    out.value(static_cast<std::uint8_t>(b));
  for (double x : {r.volume, r.area}) out.value(x);
  write_points(out, {r.bbox.min, r.bbox.max});
}

MeshReport read_report(ByteReader& in) {
  MeshReport r;
  for (std::size_t* n : {&r.vertices, &r.faces, &r.components, &r.boundary_edges,
                         &r.non_manifold_edges, &r.non_manifold_vertices, &r.degenerate_faces,
                         &r.duplicate_faces, &r.isolated_vertices, &r.duplicate_vertices})
    *n = static_cast<std::size_t>(in.value<std::uint64_t>());
  for (bool* b :
       {&r.closed, &r.manifold, &r.consistently_oriented, &r.self_intersecting, &r.outward})
    *b = in.value<std::uint8_t>() != 0;
  r.volume = in.value<double>();
  r.area = in.value<double>();
  const std::vector<Vec3> box = read_points(in);
  if (box.size() != 2) throw MalformedBytes("mesh report: a bounding box needs two corners");
  r.bbox.min = box[0];
  r.bbox.max = box[1];
  return r;
}

}  // namespace

MeshReport analyze_mesh(const SurfaceMesh& m) {
  ContentHash hash;
  hash.add("mesh report").add_value(kMeshReportCacheVersion).add(CGAL_VERSION_STR);
  add_to_hash(hash, m);
  std::string key = hash.hex();
  if (std::optional<MeshReport> known = recent_reports.find(key)) return *known;
  const MeshReport report = m.faces.size() < kStoredReportMinFaces
                                ? compute_mesh_report(m)
                                : cached<MeshReport>(
                                      "meshreport", key, [&] { return compute_mesh_report(m); },
                                      write_report, read_report);
  recent_reports.keep(std::move(key), report);
  return report;
}

namespace {

MeshReport compute_mesh_report(const SurfaceMesh& m) {
  MeshReport r;
  r.vertices = m.vertices.size();
  r.faces = m.faces.size();
  r.bbox = bounding_box(m);

  std::vector<char> used(m.vertices.size(), 0);
  std::map<std::array<int, 3>, int> face_seen;
  for (const auto& f : m.faces) {
    for (int v : f) used[v] = 1;
    if (is_degenerate(m, f)) ++r.degenerate_faces;
    if (!face_seen.emplace(sorted_corners(f), 0).second) ++r.duplicate_faces;
  }
  r.area = surface_area(m);
  r.isolated_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  {
    std::map<std::array<double, 3>, int> positions;
    for (const Vec3& p : m.vertices)
      if (!positions.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, 0).second)
        ++r.duplicate_vertices;
  }

  const auto uses = sorted_edge_uses(m);
  UnionFind faces_uf(m.faces.size());
  bool consistent = true;
  for_each_edge(uses, [&](const EdgeUse* e, std::size_t n) {
    if (n == 1) ++r.boundary_edges;
    if (n >= 3) ++r.non_manifold_edges;
    if (n == 2 && e[0].forward == e[1].forward) consistent = false;
    for (std::size_t k = 1; k < n; ++k) faces_uf.unite(e[0].face, e[k].face);
  });
  std::vector<char> root_seen(m.faces.size(), 0);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const std::size_t root = faces_uf.find(f);
    if (!root_seen[root]) {
      root_seen[root] = 1;
      ++r.components;
    }
  }
  r.non_manifold_vertices = count_non_manifold_vertices(m);
  r.closed = r.boundary_edges == 0 && !m.faces.empty();
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.consistently_oriented = consistent && r.non_manifold_edges == 0;
  r.volume = signed_volume(m);
  r.self_intersecting = self_intersects(m);
  r.outward = r.closed && r.consistently_oriented && r.volume > 0;
  return r;
}

}  // namespace

bool is_solid_surface(const MeshReport& r) {
  return r.closed && r.manifold && r.consistently_oriented && r.outward && !r.self_intersecting &&
         r.degenerate_faces == 0 && r.duplicate_faces == 0;
}

std::vector<std::string> solid_surface_problems(const MeshReport& r) {
  std::vector<std::string> problems;
  if (is_solid_surface(r)) return problems;
  if (!r.closed)
    problems.push_back("open (" + std::to_string(r.boundary_edges) + " boundary edges)");
  if (r.non_manifold_edges)
    problems.push_back("non-manifold (" + std::to_string(r.non_manifold_edges) + " edges)");
  if (r.non_manifold_vertices)
    problems.push_back("non-manifold (" + std::to_string(r.non_manifold_vertices) + " vertices)");
  if (r.closed && r.manifold && !r.consistently_oriented)
    problems.push_back("inconsistently oriented");
  // A volume that is zero (or not a number) says nothing about the orientation.
  if (r.closed && r.consistently_oriented && !r.outward)
    problems.push_back(r.volume < 0 ? "oriented inward" : "enclosing no volume");
  if (r.self_intersecting) problems.push_back("self-intersecting");
  if (r.degenerate_faces)
    problems.push_back(std::to_string(r.degenerate_faces) + " degenerate faces");
  if (r.duplicate_faces) problems.push_back(std::to_string(r.duplicate_faces) + " duplicate faces");
  return problems;
}

void require_solid_surface(const MeshReport& r, const std::string& what) {
  if (is_solid_surface(r)) return;
  const std::vector<std::string> problems = solid_surface_problems(r);
  std::string joined;
  for (const auto& p : problems) joined += (joined.empty() ? "" : ", ") + p;
  throw InputError(what + ": needs a closed, manifold, outward surface but it is " + joined +
                   " (try --repair)");
}

namespace {

std::vector<int> merge_vertices(const SurfaceMesh& m, double tolerance, std::vector<Vec3>& merged) {
  std::vector<int> remap(m.vertices.size());
  if (tolerance <= 0) {
    std::map<std::array<double, 3>, int> index;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Vec3& p = m.vertices[i];
      auto [it, inserted] = index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                                          static_cast<int>(merged.size()));
      if (inserted) merged.push_back(p);
      remap[i] = it->second;
    }
    return remap;
  }
  // Grid hashing: a vertex joins the first earlier representative within the tolerance.
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto cell = [&](const Vec3& p, int dx, int dy, int dz) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / tolerance)) + dx;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / tolerance)) + dy;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() / tolerance)) + dz;
    return (static_cast<std::uint64_t>(ix) * 73856093u) ^
           (static_cast<std::uint64_t>(iy) * 19349663u) ^
           (static_cast<std::uint64_t>(iz) * 83492791u);
  };
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& p = m.vertices[i];
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(cell(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (int rep : it->second)
            if ((merged[rep] - p).norm() <= tolerance) {
              found = rep;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(merged.size());
      merged.push_back(p);
      grid[cell(p, 0, 0, 0)].push_back(found);
    }
    remap[i] = found;
  }
  return remap;
}

// Orients faces consistently through their manifold edges, then turns each closed component
// outward. Returns the number of faces whose orientation changed.
std::size_t orient_faces(SurfaceMesh& m) {
  const auto uses = sorted_edge_uses(m);
  std::vector<std::vector<std::pair<std::uint32_t, bool>>> neighbours(m.faces.size());
  // neighbour g of f, and whether f and g currently run the shared edge the same way.
  for_each_edge(uses, [&](const EdgeUse* e, std::size_t n) {
    if (n != 2) return;
    const bool same = e[0].forward == e[1].forward;
    neighbours[e[0].face].push_back({e[1].face, same});
    neighbours[e[1].face].push_back({e[0].face, same});
  });
  std::vector<int> component(m.faces.size(), -1);
  std::vector<char> flip(m.faces.size(), 0);
  std::vector<std::vector<std::uint32_t>> components;
  for (std::size_t seed = 0; seed < m.faces.size(); ++seed) {
    if (component[seed] >= 0) continue;
    const int id = static_cast<int>(components.size());
    components.emplace_back();
    std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(seed)};
    component[seed] = id;
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      components[id].push_back(f);
      for (auto [g, same] : neighbours[f]) {
        if (component[g] >= 0) continue;
        component[g] = id;
        flip[g] = static_cast<char>(flip[f] ^ same);
        stack.push_back(g);
      }
    }
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (flip[f]) std::swap(m.faces[f][1], m.faces[f][2]);
  for (const auto& faces : components) {
    double volume = 0;
    for (auto f : faces) {
      const auto& c = m.faces[f];
      volume += triple(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]]);
    }
    if (volume < 0)
      for (auto f : faces) {
        std::swap(m.faces[f][1], m.faces[f][2]);
        flip[f] ^= 1;
      }
  }
  return static_cast<std::size_t>(std::count(flip.begin(), flip.end(), 1));
}

std::vector<std::vector<std::uint32_t>> edge_components(const SurfaceMesh& m) {
  const auto uses = sorted_edge_uses(m);
  UnionFind uf(m.faces.size());
  for_each_edge(uses, [&](const EdgeUse* e, std::size_t n) {
    for (std::size_t k = 1; k < n; ++k) uf.unite(e[0].face, e[k].face);
  });
  std::map<std::size_t, std::vector<std::uint32_t>> groups;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    groups[uf.find(f)].push_back(static_cast<std::uint32_t>(f));
  std::vector<std::vector<std::uint32_t>> out;
  for (auto& [root, faces] : groups) out.push_back(std::move(faces));
  return out;
}

}  // namespace

SurfaceMesh repair_mesh(const SurfaceMesh& input, const RepairOptions& options, RepairReport* out) {
  RepairReport report;
  SurfaceMesh m;
  std::vector<int> remap(input.vertices.size());
  if (options.merge) {
    remap = merge_vertices(input, options.merge_tolerance, m.vertices);
  } else {
    m.vertices = input.vertices;
    std::iota(remap.begin(), remap.end(), 0);
  }
  report.merged_vertices = input.vertices.size() - m.vertices.size();
  if (report.merged_vertices)
    report.changes.push_back("merged " + count_text(report.merged_vertices, "duplicate vertex") +
                             (options.merge_tolerance > 0
                                  ? " (tolerance " + std::to_string(options.merge_tolerance) + ")"
                                  : ""));

  std::map<std::array<int, 3>, int> face_seen;
  for (const auto& f : input.faces) {
    const std::array<int, 3> g{remap[f[0]], remap[f[1]], remap[f[2]]};
    if (is_degenerate(m, g)) {
      ++report.removed_degenerate_faces;
      continue;
    }
    if (!face_seen.emplace(sorted_corners(g), 0).second) {
      ++report.removed_duplicate_faces;
      continue;
    }
    m.faces.push_back(g);
  }
  if (report.removed_degenerate_faces)
    report.changes.push_back("removed " +
                             count_text(report.removed_degenerate_faces, "degenerate face"));
  if (report.removed_duplicate_faces)
    report.changes.push_back("removed " +
                             count_text(report.removed_duplicate_faces, "duplicate face"));

  report.reoriented_faces = orient_faces(m);
  if (report.reoriented_faces)
    report.changes.push_back("reoriented " + count_text(report.reoriented_faces, "face") +
                             " (consistent, outward)");

  if (options.keep_largest_component) {
    auto comps = edge_components(m);
    if (comps.size() > 1) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < comps.size(); ++i)
        if (comps[i].size() > comps[best].size()) best = i;
      std::vector<std::array<int, 3>> kept;
      for (auto f : comps[best]) kept.push_back(m.faces[f]);
      std::sort(kept.begin(), kept.end());
      m.faces = std::move(kept);
      report.removed_components = comps.size() - 1;
      report.changes.push_back("removed " +
                               count_text(report.removed_components, "smaller component") +
                               ", kept the largest");
    }
  }

  // Drop vertices no face uses, keeping the order of the others.
  std::vector<int> new_index(m.vertices.size(), -1);
  for (const auto& f : m.faces)
    for (int v : f) new_index[v] = 0;
  std::vector<Vec3> vertices;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (new_index[v] == 0) {
      new_index[v] = static_cast<int>(vertices.size());
      vertices.push_back(m.vertices[v]);
    }
  for (auto& f : m.faces)
    for (int& v : f) v = new_index[v];
  report.removed_isolated_vertices = m.vertices.size() - vertices.size();
  m.vertices = std::move(vertices);
  if (report.removed_isolated_vertices)
    report.changes.push_back("removed " +
                             count_text(report.removed_isolated_vertices, "unused vertex"));
  if (out) *out = report;
  return m;
}

std::vector<SurfaceMesh> split_components(const SurfaceMesh& mesh) {
  std::vector<SurfaceMesh> parts;
  for (const auto& faces : edge_components(mesh)) {
    SurfaceMesh& part = parts.emplace_back();
    std::unordered_map<int, int> index;
    for (std::uint32_t f : faces) {
      std::array<int, 3> face{};
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.faces[f][k];
        auto [it, added] = index.emplace(v, static_cast<int>(part.vertices.size()));
        if (added) part.vertices.push_back(mesh.vertices[v]);
        face[k] = it->second;
      }
      part.faces.push_back(face);
    }
  }
  return parts;
}

}  // namespace cagebench
