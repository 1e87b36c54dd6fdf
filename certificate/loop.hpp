#pragma once
// Helpers on caging loops (cagebench::Loop): the closed polyline they form, their tool and gap
// segments, and the longest gap (the epsilon' of an epsilon'-augmented loop, Definition 18).

#include "cagebench/geometry/distance.hpp"
#include "cagebench/geometry/types.hpp"

#include <vector>

namespace cagebench {

// A plain loop from a closed point list: the points are joined in order and the last one back to
// the first (a repeated first point at the end is accepted). Needs at least three points.
Loop plain_loop(const Polyline& closed_points);

// The closed polyline the loop runs along, tool curves and gap segments alike, as its vertices in
// order: the segment from the last vertex back to the first closes it. Consecutive repeated points
// (where one tool ends and the next begins, or the closing point of a plain loop) appear once.
Polyline loop_polygon(const Loop& loop);

// Every point of every tool curve, in order (the convex hull of these is S(l)).
Polyline loop_points(const Loop& loop);

// The segments of the tool curves, Gamma (zero-length segments left out).
std::vector<Segment> tool_segments(const Loop& loop);

// Gamma for distance queries: tool_segments, plus a zero-length segment at each tool curve that
// is a single point (or one point repeated), which tool_segments leaves out.
std::vector<Segment> gamma_segments(const Loop& loop);

// The virtual gap segments of positive length: from tools[i].back() to tools[i+1].front().
std::vector<Segment> gap_segments(const Loop& loop);

// The length of the longest gap segment (0 for a plain loop): the loop's epsilon'.
double longest_gap(const Loop& loop);

// A sound upper bound on the largest distance from a point of a gap segment to the tool curves
// Gamma (0 for a plain loop). Every gap joins the ends of two tool curves, so it is never above
// half the longest gap; where other tool curves pass near a gap it is smaller. The distance to
// Gamma is 1-Lipschitz along a gap, so samples every h give the bound max + h / 2 (plus 1e-9 of
// the gap for rounding). When gaps times 65 samples times segments pass kGapReachDirectAbove,
// the distances come from a bounding volume hierarchy over the segments (near-linear work for a
// loop of many short tools) instead of comparing every segment.
constexpr double kGapReachDirectAbove = 5e7;
double gap_reach(const Loop& loop);

// The length up to which a gap is rounding where one tool curve ends and the next begins, not
// a gap: 1e-9 of the diagonal of the bounding box of the loop's points (loop_points).
double gap_tolerance(const Loop& loop);

// True when some gap is longer than gap_tolerance(loop): an epsilon'-augmented loop
// (Definition 18) whose certificate needs Corollary 1 or Proposition 2. A loop whose gaps are
// all within the tolerance counts as closed.
bool is_augmented(const Loop& loop);

}  // namespace cagebench
