#pragma once
// The exact linking number of two closed polylines (Definition 6 / 7 of the paper).

#include "cagebench/geometry/types.hpp"

#include <cstddef>

namespace cagebench {

struct LinkingResult {
  bool curves_intersect = false;      // the curves meet (distance exactly 0): lk is undefined
  int linking_number = 0;             // lk(a, b), meaningful only when !curves_intersect
  Vec3 direction = Vec3::Zero();      // the projection direction whose diagram was counted
  std::size_t crossings = 0;          // crossings of the diagram (both over- and under-crossings)
  Vec3 meeting_point = Vec3::Zero();  // when the curves intersect: a point near where they meet
};

// lk(a, b) of two closed polylines given by their vertices (the last vertex joins the first; a
// repeated first vertex at the end and consecutive repeated vertices are ignored). The integer is
// a signed crossing count of a generic parallel projection in which every decision (do two
// projected segments cross, which one is above, the sign of the crossing) is the sign of a
// determinant evaluated exactly (floating-point filter, exact fallback). A direction in which
// some decision is degenerate (a vertex projecting onto the other curve, a segment parallel to the
// direction) is rejected and another one is tried. Curves that touch or cross are reported as
// such, never with an integer. Its sign agrees with the Gauss integral
//   lk = 1/(4 pi) \oint\oint <(a(s) - b(t)) / |a(s) - b(t)|^3, a'(s) x b'(t)> ds dt.
// Cost: O((n + m) log(n + m) + k) for k pairs of segments whose projected boxes overlap.
// Throws InputError when a curve has fewer than two distinct vertices.
LinkingResult linking_number(const Polyline& a, const Polyline& b);

}  // namespace cagebench

namespace cagebench {

// Exact: is the closed polyline (vertices as for linking_number) a simple closed curve, that is,
// do only consecutive segments meet, and those only at their shared vertex?
bool is_simple_closed(const Polyline& closed);

// Exact: is the open polyline simple (an embedded path)? Consecutive repeated points count once.
bool is_simple_path(const Polyline& path);

// Exact: do the two open polylines share a point?
bool polylines_meet(const Polyline& a, const Polyline& b);

}  // namespace cagebench
