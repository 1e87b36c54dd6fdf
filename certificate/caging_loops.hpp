#pragma once
// Caging loops on the surface around necks and double forks (Algorithm 3), each certified.

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/surface_loops.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/types.hpp"

#include <optional>
#include <string>

namespace cagebench {

struct CagingLoopOptions {
  // Surface loops are lifted off the surface along the vertex normals by this much (metres) so
  // that they do not touch the object (Theorems 1 and 2 need O and l disjoint). 0: 1e-4 of the
  // object's bounding-box diagonal.
  double lift = 0;
  // Shorten a verified loop by straightening it (chords clear of the surface); the shorter loop
  // is kept only when it verifies too.
  bool shorten = true;
  // The point M the region grows around; unset: neck_loop_start / fork_loop_start.
  std::optional<Vec3> start;
  LoopGrowthOptions growth;
  CertificateOptions certificate;
};

// A surface loop around one feature and its certificate.
struct FeatureLoop {
  FeatureKind kind = FeatureKind::kNeck;
  bool found = false;         // a loop that verifies was found
  Loop loop;                  // the verified loop (or the best rejected candidate)
  double length = 0;          // metres
  Vec3 start = Vec3::Zero();  // M: the point the region grew around
  int start_vertex = -1;
  std::size_t candidates = 0;
  Certificate certificate;  // of `loop`
  std::string reason;       // why no loop verified (empty when found)
};

// The start point M of Algorithm 3 for a neck: the point of its path nearest to the surface.
Vec3 neck_loop_start(const SurfaceQueries& surface, const Neck& neck);
// For a double fork: the central point nearest to the surface (the thinnest central part).
Vec3 fork_loop_start(const SurfaceQueries& surface, const DoubleFork& fork);

// Grows loops around the neck (Algorithm 3) and returns the first whose certificate says caged,
// optionally shortened; otherwise the candidate with the fewest failing conditions and why.
FeatureLoop neck_caging_loop(const SurfaceGraph& graph, const SurfaceQueries& surface,
                             const Neck& neck, const CagingLoopOptions& options = {});
FeatureLoop fork_caging_loop(const SurfaceGraph& graph, const SurfaceQueries& surface,
                             const DoubleFork& fork, const CagingLoopOptions& options = {});

}  // namespace cagebench
