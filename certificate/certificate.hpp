#pragma once
// Certificates that a loop cages an object (Algorithm 7, checked against every hypothesis of
// Theorems 1 and 2, Proposition 2 and Corollary 1, plus the reach condition rho(l) < d for
// necks and Corollary 1's gap condition in the sharp form gap_reach < epsilon; both are proved
// in docs/conditions.md), and by linking with a loop inside the object (handles, proved there).

#include "cagebench/geometry/disc_radius.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/types.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {

// How p_aug, the path from u to v outside S(l), is built.
enum class AugmentationMethod {
  kNone,        // none: not tried (an end point lies in S(l)) or neither construction succeeded
  kScaledHull,  // Algorithm 7: over the edges of the hull scaled by 2
  kRadial,      // out from the hull's centroid, around a far sphere, back in
};

// The paths of a feature: a neck's p, a double fork's p and p'.
enum class FeaturePath { kP, kPPrime };

enum class Verdict {
  kCaged,      // every condition of the certificate's theorem holds
  kUndecided,  // some condition fails (listed in Certificate::reasons)
};

// The result a certificate applies.
enum class TheoremKind {
  kNone,           // none was tried
  kTheorem1,       // a double fork and a closed loop
  kTheorem2,       // a neck
  kProposition2,   // a double fork and an augmented loop
  kCorollary1,     // a neck's augmented loop refused by the gap condition alone
  kHandleLinking,  // a loop linked with a loop inside the object (docs/conditions.md, Handles)
};

// A theorem and its qualifiers, as a certificate applies it.
struct Theorem {
  TheoremKind kind = TheoremKind::kNone;
  bool reach = false;  // Theorem 2 by the reach condition rho(l) < d, not diam(S(l)) < d
  // Theorem 2 by the disc condition (docs/conditions.md): some end point is blocked by a flat
  // disc the object holds about it, not by its ball; `reach` then says a ball-blocked end
  // needed rho(l).
  bool disc = false;
  bool corollary_1 = false;  // Theorem 2 with Corollary 1: the loop is augmented
  // Corollary 1 / Proposition 2 by the sharp gap condition gap_reach < epsilon, where the
  // paper's epsilon' < epsilon does not hold (docs/conditions.md).
  bool gap_reach = false;
  bool operator==(const Theorem&) const = default;
};

// What keeps an end point of a neck path out of S(l) (docs/conditions.md, the disc condition).
enum class EndBlock {
  kNone,  // neither its ball nor a disc (or not tried)
  kBall,  // its ball: d_end above diam(S(l)) or rho(l)
  kDisc,  // a cylinder about it of radius above diam(S(l)) + gap / 2, half height gap / 2
};

struct CertificateOptions {
  AugmentationMethod augmentation = AugmentationMethod::kScaledHull;  // the other: the fallback
  // rho(l) is bounded to within this (metres); 0 = 1e-3 * diam(S(l)). Refinement also stops
  // as soon as rho(l) < d or rho(l) >= d is settled.
  double reach_tolerance = 0;
  // The paths' epsilon as proven_path_epsilon gave them for this feature (neck: {p}; fork:
  // {p, p_prime}), to skip recomputing them for every loop; empty: computed.
  std::vector<double> path_epsilons;
  // Corollary 1 / Proposition 2 as the paper states them, epsilon' < epsilon, instead of the
  // sharp form gap_reach < epsilon (docs/conditions.md).
  bool paper_gap = false;
  // The widest discs about the neck path's ends (u, v) as an earlier certificate of the same
  // neck found them (Certificate::end_discs where end_disc_searched), to skip the search: used
  // when the centre and the half height match. Empty: searched.
  std::array<std::optional<Disc>, 2> end_discs;
};

// One path of the feature (p, or p' of a double fork) and its linking with the loop.
struct PathLinking {
  FeaturePath path = FeaturePath::kP;
  bool simple = false;         // the path is an embedding (no self-intersection)
  bool inside_object = false;  // starts inside the object and never meets its surface
  double epsilon = 0;          // proven lower bound on the path's distance to the surface:
                               // the feature's epsilon or 3/4, 1/2, 1/4 of it, whichever
                               // ball tests prove first, else the distance itself (0 when
                               // the path leaves the object)
  bool u_outside_S = false;    // first end point outside S(l)
  bool v_outside_S = false;    // last end point outside S(l)
  AugmentationMethod augmentation_method = AugmentationMethod::kNone;  // that built p_aug
  Polyline augmentation;          // p_aug from u to v, outside S(l)
  bool curves_intersect = false;  // l meets p o -p_aug: no linking number
  int lk = 0;                     // lk(l, p o -p_aug)
};

// The interior loop h of a handle certificate and its linking with the caging loop.
struct HandleLinking {
  std::size_t points = 0;         // vertices of h (a closed polygon)
  bool inside_object = false;     // h lies in the interior: no segment meets the surface
  bool curves_intersect = false;  // l meets h: no linking number
  int lk = 0;                     // lk(l, h)
};

struct Certificate {
  FeatureKind feature = FeatureKind::kNeck;  // unused by a handle certificate (see is_handle)
  Verdict verdict = Verdict::kUndecided;     // kCaged only when every condition of `theorem` holds
  Theorem theorem;                           // for undecided, the one tried
  std::vector<std::string> reasons;          // every condition that fails, named (empty when caged)

  std::vector<PathLinking> paths;  // p (and p_prime)

  // The loop.
  bool loop_simple = false;  // the loop is a simple closed curve
  // Some gap is longer than gap_tolerance(loop), 1e-9 of the diagonal of the loop's bounding
  // box (certificate/loop.hpp). A shorter gap is rounding where two tool curves meet: the loop
  // counts as closed and the theorem is named without Corollary 1 (Theorem 1, not
  // Proposition 2, for a fork), but the gap condition is still checked (docs/conditions.md).
  bool augmented = false;
  double gap = 0;           // epsilon': the longest gap segment
  double gap_reach = 0;     // sound upper bound on max over gap points of dist(., Gamma),
                            // at most gap / 2: Corollary 1 needs it below epsilon
  bool paper_gap = false;   // the gap was held to the paper's epsilon' < epsilon instead
  int hull_dimension = 0;   // 3, or 2 for a planar loop
  double diam_S = 0;        // diam(S(l))
  double clearance = 0;     // least distance between the tool curves and the object
  bool penetrates = false;  // a tool curve meets the object (O n Gamma != empty)

  // The reach rho(l) = max over S(l) of dist(., Gamma) (necks only).
  bool reach_checked = false;
  double rho = 0;        // sound upper bound
  double rho_lower = 0;  // a value attained at rho_farthest (rho >= rho_lower)
  Vec3 rho_farthest = Vec3::Zero();

  // The disc condition (necks), tried when neither diam(S(l)) < d nor rho(l) < d holds: each
  // end point (u, v) blocked by its ball or by the largest disc found about it.
  bool disc_checked = false;
  std::array<EndBlock, 2> end_block{EndBlock::kNone, EndBlock::kNone};
  std::array<double, 2> end_d{0, 0};  // each end's ball radius (as d_measured, per end)
  std::array<Disc, 2> end_discs;      // the largest disc found about each end
  std::array<bool, 2> end_disc_searched{false, false};  // end_discs[e] was searched for
  double disc_needed = 0;  // a disc must be wider than diam(S(l)) + gap / 2

  // The feature's sizes: `d` and `epsilon` are those the conditions use, the smaller of the
  // feature's claim and what the mesh shows.
  double d = 0;
  double d_feature = 0;
  double d_measured = 0;  // neck: the end points' distance to the surface, capped at the
                          // claimed d when a ball test proves that; fork: least of
                          // dist(p, {u', v'}) and dist(p', {u, v})
  double epsilon = 0;
  double epsilon_feature = 0;
  double epsilon_measured = 0;  // least PathLinking::epsilon of the path(s)
  bool paths_meet = true;       // double fork: p and p' share a point (Definition 12)
  bool ends_outside_S = false;  // every end point of every path lies outside S(l)

  // A handle certificate (theorem kHandleLinking): h and lk(l, h); `epsilon` is epsilon_h, h's
  // distance to the surface.
  HandleLinking handle;

  bool caged() const { return verdict == Verdict::kCaged; }
  // Certified (or tried) through a handle by linking (verify_handle), not a neck or a fork.
  bool is_handle() const { return theorem.kind == TheoremKind::kHandleLinking; }
};

// The epsilon a certificate uses for `path` when the path lies inside the object: `claimed` when
// ball tests (pieces halved up to 6 times) prove the path that clear of the surface; otherwise
// the larger of the path's measured distance to the surface and the largest of 0.98, 0.95, 0.9,
// 3/4, 1/2, 1/4 times `claimed` that ball tests prove. It depends on the path alone, not on the
// loop.
double proven_path_epsilon(const SurfaceQueries& object, const Polyline& path, double claimed);

// Certifies a neck caged by a loop (Theorem 2 for diam(S(l)) < d or the reach condition
// rho(l) < d, else the disc condition, each end blocked by its ball or a flat disc; with Corollary
// 1 for an augmented loop, which also needs every gap point closer than epsilon to the tool curves:
// gap_reach < epsilon, implied by epsilon' < epsilon; that condition is checked for every loop with
// a gap, augmented or not). `object` must be a closed surface. Every failing condition is listed in
// `reasons`.
Certificate verify_neck(const SurfaceMesh& object, const Loop& loop, const Neck& neck,
                        const CertificateOptions& options = {});
Certificate verify_neck(const SurfaceQueries& object, const Loop& loop, const Neck& neck,
                        const CertificateOptions& options = {});

// Certifies a double fork caged by a loop (Theorem 1; Proposition 2 for an augmented loop; the
// gap condition is checked for every loop with a gap).
Certificate verify_fork(const SurfaceMesh& object, const Loop& loop, const DoubleFork& fork,
                        const CertificateOptions& options = {});
Certificate verify_fork(const SurfaceQueries& object, const Loop& loop, const DoubleFork& fork,
                        const CertificateOptions& options = {});

// --- Handles ---------------------------------------------------------------------------------
// Certifies that `loop` cages the object through a handle by linking (docs/conditions.md,
// "Handles"): the tool curves do not meet the object, `h` (a closed polygon: its last vertex
// joins its first) lies in the object's interior, lk(l, h) != 0 computed exactly, and for a loop
// with a gap of positive length gap_reach < epsilon_h, epsilon_h being h's distance to the
// surface. The theorem is TheoremKind::kHandleLinking (gap_reach set when a gap had to be
// checked), so is_handle() holds; `epsilon` is epsilon_h, `handle` holds lk. Throws InputError for
// an empty loop or an h of fewer than three distinct points.
Certificate verify_handle(const SurfaceQueries& object, const Loop& loop, const Polyline& h);
Certificate verify_handle(const SurfaceMesh& object, const Loop& loop, const Polyline& h);

// The closed curve p o -p_aug: the path from u to v, then the augmentation back from v to u.
Polyline close_with_augmentation(const Polyline& path, const Polyline& augmentation);

}  // namespace cagebench
