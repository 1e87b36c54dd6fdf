#pragma once
// Neck detection (section VI-A, Algorithm 1): the superlevel filtration of the distance to the
// surface over a tetrahedral mesh, read with 0-dimensional persistence.

#include "cagebench/base/stage.hpp"
#include "cagebench/features/distance_field.hpp"
#include "cagebench/geometry/disc_radius.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace cagebench {

// A 0-dimensional persistence pair of the superlevel filtration: the component born at vertex
// `birth_vertex` (a local maximum of the distance, value `birth`) dies at vertex `death_vertex`
// (value `death`, the merge level), where it merges into the older component whose deepest vertex
// is `elder_vertex`. Essential components never die: death_vertex = elder_vertex = -1, death = 0.
struct PersistencePair {
  int birth_vertex = -1;
  int death_vertex = -1;
  int elder_vertex = -1;
  double birth = 0;
  double death = 0;
};

// The superlevel filtration's result: its persistence pairs and the maximum spanning forest that
// the union-find pass builds (edges joining components, in merge order), in which the path
// between two vertices maximises the smallest value along it.
struct SuperlevelFiltration {
  std::vector<PersistencePair> pairs;      // positive-persistence pairs, in merge order
  std::vector<PersistencePair> essential;  // one per connected component of the mesh
  std::vector<std::array<int, 2>> forest;  // maximum spanning forest edges
};

// The 0-dimensional persistence of the superlevel filtration of `value` on the vertex-edge graph of
// the tetrahedra (lower-star filtration of -value): vertices enter in decreasing value (ties by
// index), an edge enters with its lower end. One union-find pass (path halving, union by
// rank); at a merge the younger component (later birth) dies (elder rule). Pairs whose birth
// equals their death are left out. Requires value.size() == vertex_count.
SuperlevelFiltration superlevel_filtration(std::size_t vertex_count,
                                           const std::vector<std::array<int, 4>>& tets,
                                           const std::vector<double>& value);

// The same on any graph: `edges` joins vertex pairs (repeats are fine). The tet version is this
// one on every tet's six edges, listed tet by tet.
SuperlevelFiltration superlevel_filtration(std::size_t vertex_count,
                                           const std::vector<std::array<int, 2>>& edges,
                                           const std::vector<double>& value);

struct NeckOptions {
  // Smallest d (metres) of a reported neck. Negative: the default, a quarter of the largest
  // distance to the surface found in the object (the radius of its largest inscribed ball).
  double min_d = -1;
  // Smallest persistence relative to d: a candidate is kept when birth - merge level is at least
  // this fraction of its birth value. Smaller dips are sampling noise of the distance on the mesh
  // (a ball or a torus has many such local maxima), not a narrow part between wide ones.
  double min_relative_persistence = 0.2;
  // Tetrahedralisation options (used by the surface entry point).
  TetOptions tet;
  // Climb each end to a local maximum of the distance to the surface, off the mesh vertices, so
  // that d does not depend on where the mesh happens to put vertices (needs the surface).
  bool refine_ends = true;
  // Also look for disc-ended necks (find_disc_ended_necks; needs the surface): appended after
  // the ball-ended ones, which are the same with or without them.
  bool disc_ends = true;
  // A disc-ended neck has an end whose flat disc is at least this many times wider than its
  // ball (R(u) >= disc_dominance * d(u)); ends where balls and discs agree are left to the
  // ball-ended necks.
  double disc_dominance = 2;
};

// What is known of each reported neck beyond Definition 14's values.
struct NeckDetail {
  double merge_level = 0;  // distance at the vertex where the two components merge
  Vec3 merge_point = Vec3::Zero();
  int birth_vertex = -1;  // tet-mesh vertices: the younger component's deepest, the elder's
  int elder_vertex = -1;
  int death_vertex = -1;
  // Disc-ended necks (find_disc_ended_necks): the vertices above are -1, merge_point is the
  // centroid of the tetrahedron where the two wide parts merge, end_discs[0], [1] are the widest
  // flat discs found about path.front() and path.back(), and narrow_point is the middle (by
  // length) of the longest stretch of the path whose width w stays below halfway between the
  // merge level and the narrower end's width: the narrow part, around which its loop grows.
  bool disc_ended = false;
  std::array<Disc, 2> end_discs;
  Vec3 narrow_point = Vec3::Zero();
};

struct NeckReport {
  std::vector<Neck> necks;          // most cageable first: larger d, then larger d - epsilon
  std::vector<NeckDetail> details;  // details[i] belongs to necks[i]
  std::size_t tet_vertices = 0;
  std::size_t tets = 0;
  std::size_t surface_vertices = 0;
  double cell_size = 0;               // of the tetrahedralisation (0 when a mesh was given)
  double max_distance = 0;            // largest distance to the surface over the vertices
  double min_d = 0;                   // the threshold applied
  std::size_t persistence_pairs = 0;  // positive-persistence pairs of the filtration
  std::size_t candidates = 0;         // pairs passing the thresholds, before merging duplicates
  std::size_t disc_candidates = 0;    // the same for disc-ended necks
};

// Finds the necks of the solid bounded by `surface` (closed, outward, not self-intersecting;
// InputError otherwise): tetrahedralises it, computes the distance of every vertex to the surface,
// runs superlevel_filtration and turns each pair with birth >= min_d and enough persistence into a
// neck: the path joins the deepest vertices of the two merging components through the maximum
// spanning forest (a maximin path: its smallest vertex distance is the merge level); d is the
// smaller distance of its ends and epsilon the certified minimum distance along the polyline.
// Necks with d <= epsilon are dropped; of near-duplicates (merge points within epsilon of each
// other and ends within d) the more cageable is kept. Reports the stages kTetrahedralisation,
// kDistanceField and kNeckSearch to `listener`.
NeckReport find_necks(const SurfaceMesh& surface, const NeckOptions& options = {},
                      const StageListener& listener = {});

// Disc-ended necks: narrow parts between two wide parts of which at least one is thin, so that
// it holds a large flat disc but only a small ball (a spool's flange, a plate, a glass's foot).
// The nodes are the tetrahedra's centroids, joined across shared faces. Each node's width is
// w = max(d, R), d its distance to `surface` and R the flat disc about it normal to the direction
// to its nearest surface point (the normal of a thin part there). The wide parts are the
// superlevel components of w; each persistence pair with birth >= min_d (default: a quarter of
// the largest w) and persistence at least half its birth (a disc blocks only loops narrower than
// itself, and a loop around the narrow part is at least twice as wide; or more when
// min_relative_persistence asks for more) whose birth or elder end has
// R >= disc_dominance * d gives a neck: its path the maximin path of d between the two ends
// through the dual graph (the bottleneck path of the distance field), d the smaller end distance
// and epsilon the certified distance along the path. The ends' widest discs are then searched
// over orientations (largest_disc). A neck whose ends lie in one wide part (one end in the
// other's disc: within its radius across and a quarter of it along its normal) is dropped, and of
// necks joining the same two wide parts the more persistent is kept. Deterministic.
struct DiscNeckSearch {
  std::vector<Neck> necks;          // most persistent first
  std::vector<NeckDetail> details;  // details[i] belongs to necks[i]
  std::size_t candidates = 0;       // pairs passing the thresholds
};
DiscNeckSearch find_disc_ended_necks(const TetMesh& mesh, const SurfaceQueries& surface,
                                     const NeckOptions& options = {});

// The same from a tetrahedral mesh and the distance of its vertices. With `surface`, the ends are
// refined (options.refine_ends) and epsilon is certified along the segments, and the disc-ended
// necks (options.disc_ends) follow the others, unless one's ends lie within d of an earlier
// neck's; without it, d and epsilon are the vertex values (birth and merge level). Reports the
// stage kNeckSearch.
NeckReport find_necks(const TetMesh& mesh, const std::vector<double>& distance,
                      const NeckOptions& options = {}, const SurfaceQueries* surface = nullptr,
                      const StageListener& listener = {});

}  // namespace cagebench
