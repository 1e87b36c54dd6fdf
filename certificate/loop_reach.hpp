#pragma once
// The reach rho(l) of a caging loop of any length: the branch and bound of
// LoopHull::reach_bound on the loop itself when it is short, on a simplification of its tool
// curves with the simplification's error added when it is long (docs/conditions.md).

#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/loop_hull.hpp"

#include <cstddef>
#include <vector>

namespace cagebench {

// Loops with more tool segments than this are simplified before their reach is bounded.
constexpr std::size_t kReachSimplifyAbove = 2048;

// Tool curves replaced by chords between some of their own vertices.
struct SimplifiedTools {
  std::vector<Polyline> tools;  // every tool's first and last point kept
  // Every point of the simplified curves lies within `error` of the original ones and every
  // point of the original curves within `error` of the simplified ones (a Hausdorff bound).
  double error = 0;
};

// Simplifies each tool curve by halving: a run of points becomes the chord between its ends when
// every point of it lies within `tolerance` of that chord, otherwise it is split at its middle
// point. O(n log n) for n points. `error` is the largest distance found (at most `tolerance`),
// plus a margin for rounding.
SimplifiedTools simplify_tools(const std::vector<Polyline>& tools, double tolerance);

// A sound upper bound on rho(l) = max over x in S(l) of dist(x, Gamma), `hull` being S(l) and
// the other arguments those of LoopHull::reach_bound. Up to kReachSimplifyAbove tool segments:
// hull.reach_bound itself. Above: the tools are simplified to within tolerance / 8 (Gamma'),
// the bound is taken over the hull of Gamma' (inside S(l)) to tolerance / 2, and twice the
// simplification error is added to it (S(l) lies within the error of that hull, Gamma within
// the error of Gamma') and taken off the value attained; the bound stays sound and within
// `tolerance` of its target, in near-linear time.
ReachBound loop_reach_bound(const Loop& loop, const LoopHull& hull, double tolerance,
                            double decide = -1);

}  // namespace cagebench
