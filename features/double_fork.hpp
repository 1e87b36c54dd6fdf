#pragma once
// Double forks (Definitions 12, 13) on a curve skeleton (section VI-B, Algorithm 2).
//
// On a tree the path between two vertices is unique, so a double fork is fixed by its four ends
// u, v, u', v': p is the tree path u -> v, p' the tree path u' -> v'. Its value
//   d = min(dist(p, u'), dist(p, v'), dist(p', u), dist(p', v)),
// distances measured to every segment of the polylines, is the supremum of the diameters: p, p'
// form a double fork of diameter d' (Definition 12, strict inequalities) for every d' < d, provided
// p and p' share a vertex. The search takes the ends among the skeleton's leaves.

#include "cagebench/base/stage.hpp"
#include "cagebench/features/skeleton.hpp"
#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <vector>

namespace cagebench {

// A double fork on a skeleton, by vertex index.
struct SkeletonFork {
  int u = -1, v = -1, u_prime = -1, v_prime = -1;
  std::vector<int> p;        // tree path u -> v
  std::vector<int> p_prime;  // tree path u' -> v'
  std::vector<int> central;  // vertices on both paths, in their order along p
  double d = 0;              // see the header comment
  double epsilon = 0;        // min skeleton size along p and p'
};

struct ForkSearchOptions {
  // < 0: report the fork with the largest d. >= 0: report forks of diameter min_d, i.e. with
  // d > min_d, the largest first.
  double min_d = -1;
  // At most this many forks are reported when min_d >= 0 (all of them are counted).
  std::size_t max_forks = 10;
};

struct ForkSearchStats {
  std::size_t leaves = 0;      // candidate ends
  std::size_t qualifying = 0;  // forks with d > min_d found (min_d >= 0 only)
  std::size_t evaluated = 0;   // end quadruples whose value was computed
};

// Searches the skeleton (a forest, as skeletonize() returns it) for double forks whose four ends
// are leaves. Without min_d it returns the one fork with the largest d (none when no fork with
// d > 0 exists); with min_d every fork with d > min_d is counted and the max_forks largest are
// returned, sorted by decreasing d (ties: by end indices). Deterministic.
std::vector<SkeletonFork> find_double_forks(const Skeleton& skeleton,
                                            const ForkSearchOptions& options = {},
                                            ForkSearchStats* stats = nullptr);

// The fork as points: p, p_prime, d, epsilon and the central vertices' positions.
DoubleFork to_double_fork(const Skeleton& skeleton, const SkeletonFork& fork);

// The double fork analysis of an object: skeleton, then search.
struct DoubleForkAnalysis {
  Skeleton skeleton;
  SkeletonStats skeleton_stats;
  ForkSearchStats search_stats;
  std::vector<SkeletonFork> skeleton_forks;
  std::vector<DoubleFork> forks;  // skeleton_forks as points, same order
};

// Skeletonizes the closed surface and searches it for double forks, reporting the stages
// kSkeleton and kForkSearch to `listener`. Throws InputError as skeletonize() does.
DoubleForkAnalysis analyze_double_forks(const SurfaceMesh& mesh,
                                        const SkeletonOptions& skeleton_options = {},
                                        const ForkSearchOptions& search_options = {},
                                        const StageListener& listener = {});

}  // namespace cagebench
