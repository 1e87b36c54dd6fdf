#include "cagebench/features/skeleton.hpp"

#include "cagebench/base/content_store.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"
#include "cagebench/geometry/union_find.hpp"
#include "cagebench/mesh/cache_codec.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/version.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace cagebench::skeleton_detail {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
// The mesh CGAL contracts internally (the skeletonization's public mTriangleMesh type), and its
// edges.
using ContractedMesh = CGAL::Mean_curvature_flow_skeletonization<Mesh>::mTriangleMesh;
using ContractedEdge = boost::graph_traits<ContractedMesh>::edge_descriptor;
}  // namespace cagebench::skeleton_detail

// CGAL orders the edges it collapses in a std::set of edge descriptors, by default by the
// halfedges' memory addresses, so that the skeleton would depend on the heap's layout. Order them
// by their halfedge indices instead (unique whenever collapses run), which depend only on the
// input.
template <>
struct std::less<cagebench::skeleton_detail::ContractedEdge> {
  bool operator()(const cagebench::skeleton_detail::ContractedEdge& a,
                  const cagebench::skeleton_detail::ContractedEdge& b) const {
    return key(a) < key(b);
  }
  static std::size_t key(const cagebench::skeleton_detail::ContractedEdge& e) {
    const auto h = e.halfedge();
    return std::min(h->id(), h->opposite()->id());
  }
};

namespace cagebench {
namespace {

using namespace skeleton_detail;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<Mesh>;
using CgalSkeleton = Skeletonization::Skeleton;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Mesh closed_cgal_mesh(const SurfaceMesh& in) {
  if (in.faces.empty()) throw InputError("skeleton: the mesh has no faces");
  for (const auto& f : in.faces)
    for (int c : f)
      if (c < 0 || static_cast<std::size_t>(c) >= in.vertices.size())
        throw InputError("skeleton: a face refers to a missing vertex");
  std::size_t rejected = 0;
  Mesh mesh = to_cgal<Mesh>(in, &rejected);
  if (rejected > 0)
    throw InputError("skeleton: the mesh is not a manifold, consistently oriented surface");
  // Unused vertices would become isolated skeleton points; drop them.
  std::vector<Mesh::Vertex_index> unused;
  for (auto vd : mesh.vertices())
    if (mesh.is_isolated(vd)) unused.push_back(vd);
  for (auto vd : unused) mesh.remove_vertex(vd);
  mesh.collect_garbage();
  if (!CGAL::is_closed(mesh)) throw InputError("skeleton: the mesh is not closed");
  return mesh;
}

}  // namespace

std::vector<std::array<int, 2>> maximum_spanning_forest(
    std::size_t vertex_count, const std::vector<std::array<int, 2>>& edges,
    const std::vector<double>& weight) {
  struct Candidate {
    double weight;
    std::array<int, 2> ends;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const int a = std::min(edges[e][0], edges[e][1]);
    const int b = std::max(edges[e][0], edges[e][1]);
    if (a == b) continue;
    candidates.push_back({weight[e], {a, b}});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.weight != y.weight) return x.weight > y.weight;
    return x.ends < y.ends;
  });
  UnionFind components(vertex_count);
  std::vector<std::array<int, 2>> kept;
  for (const Candidate& c : candidates)
    if (components.unite(c.ends[0], c.ends[1])) kept.push_back(c.ends);
  std::sort(kept.begin(), kept.end());
  return kept;
}

namespace {

// The version of skeletonize's skeletons in the content store's keys: bumped when the same input
// and options give another skeleton.
constexpr std::uint32_t kSkeletonCacheVersion = 1;

struct SkeletonResult {
  Skeleton skeleton;
  SkeletonStats stats;
};

// skeletonize's skeleton and counts, computed.
SkeletonResult compute_skeleton(const SurfaceMesh& input, const SkeletonOptions& options) {
  const Mesh mesh = closed_cgal_mesh(input);

  CgalSkeleton curve;
  {
    Skeletonization mcf(mesh);
    if (options.min_edge_length > 0) mcf.set_min_edge_length(options.min_edge_length);
    if (options.max_iterations > 0)
      mcf.set_max_iterations(static_cast<std::size_t>(options.max_iterations));
    mcf.set_quality_speed_tradeoff(options.quality_speed_tradeoff);
    mcf.set_medially_centered_speed_tradeoff(options.medially_centered_speed_tradeoff);
    mcf(curve);
  }

  Skeleton skeleton;
  const std::size_t n = boost::num_vertices(curve);
  skeleton.vertices.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = curve[i].point;
    skeleton.vertices.emplace_back(p.x(), p.y(), p.z());
  }

  // Local size: distance to the surface, 0 outside it.
  Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  CGAL::Side_of_triangle_mesh<Mesh, K> inside(tree);
  skeleton.size.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = curve[i].point;
    const bool outside = inside(p) == CGAL::ON_UNBOUNDED_SIDE;
    skeleton.size[i] = outside ? 0.0 : std::sqrt(tree.squared_distance(p));
  }

  std::vector<std::array<int, 2>> graph_edges;
  std::vector<double> weight;
  for (auto [it, end] = boost::edges(curve); it != end; ++it) {
    const int a = static_cast<int>(boost::source(*it, curve));
    const int b = static_cast<int>(boost::target(*it, curve));
    graph_edges.push_back({a, b});
    weight.push_back(std::min(skeleton.size[a], skeleton.size[b]));
  }
  skeleton.edges = maximum_spanning_forest(n, graph_edges, weight);

  SkeletonStats stats;
  stats.graph_edges = graph_edges.size();
  stats.removed_edges = graph_edges.size() - skeleton.edges.size();
  stats.components = n - skeleton.edges.size();
  return {std::move(skeleton), stats};
}

}  // namespace

Skeleton skeletonize(const SurfaceMesh& input, const SkeletonOptions& options,
                     SkeletonStats* stats) {
  ContentHash key;
  key.add("skeleton").add_value(kSkeletonCacheVersion).add(CGAL_VERSION_STR);
  add_to_hash(key, input);
  key.add_value(options.min_edge_length)
      .add_value(options.max_iterations)
      .add_value(options.quality_speed_tradeoff)
      .add_value(options.medially_centered_speed_tradeoff);
  SkeletonResult result = cached<SkeletonResult>(
      "skeleton", key.hex(), [&] { return compute_skeleton(input, options); },
      [](const SkeletonResult& r, ByteWriter& out) {
        write_points(out, r.skeleton.vertices);
        out.vector(r.skeleton.size);
        out.vector(r.skeleton.edges);
        out.value(static_cast<std::uint64_t>(r.stats.graph_edges));
        out.value(static_cast<std::uint64_t>(r.stats.removed_edges));
        out.value(static_cast<std::uint64_t>(r.stats.components));
      },
      [](ByteReader& in) {
        SkeletonResult r;
        r.skeleton.vertices = read_points(in);
        r.skeleton.size = in.vector<double>();
        r.skeleton.edges = in.vector<std::array<int, 2>>();
        r.stats.graph_edges = in.value<std::uint64_t>();
        r.stats.removed_edges = in.value<std::uint64_t>();
        r.stats.components = in.value<std::uint64_t>();
        const std::size_t n = r.skeleton.vertices.size();
        if (r.skeleton.size.size() != n) throw MalformedBytes("not one size per vertex");
        for (const auto& e : r.skeleton.edges)
          if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(std::max(e[0], e[1])) >= n)
            throw MalformedBytes("edge index out of range");
        return r;
      });
  if (stats) *stats = result.stats;
  return std::move(result.skeleton);
}

}  // namespace cagebench
