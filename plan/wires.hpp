#pragma once
// A caging loop made a tool for the planner: its tool curves as a wire of capsules (its gaps stay
// open), started clear of the object's surface.

#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/plan/collision.hpp"

#include <vector>

namespace cagebench {

struct WireTools {
  std::vector<Capsule> wires;  // one capsule per segment of the loop's tool curves
  double radius = 0;           // the wire's radius
  double largest_offset = 0;   // how far a loop point was moved out (0: none moved)
};

// The tool curves of `loop` as wires of `radius` (0: the object's bounding-box diagonal / 200). A
// loop on the surface (Algorithm 3's loops lie on it) or nearer to it than twice the radius is
// moved out along the surface normal to twice the radius; where a segment still comes within 1.25
// radii (a concave stretch), its ends go out farther (up to 8 radii) and it is split, so that
// every segment starts more than 1.25 radii from `object`. With the default radius, a wire that
// cannot be placed so is tried again at 1/2, 1/4 and 1/8 of it (`radius` of the result says which).
// Throws InputError when a loop point lies inside the object (the loop passes through it), for a
// loop without tool segments, or when no clear wire results.
WireTools wire_tools(const Loop& loop, const SurfaceMesh& object, double radius = 0);

// The wire as boxes for a physics engine's fixed tools: per capsule the box around its segment
// (the segment's length) with the square cross-section inscribed in the capsule's circle, so
// that no box reaches outside the wire the planner checks. Zero-length capsules give no box.
std::vector<OrientedBox> wire_boxes(const WireTools& wire);

// The loop with the last `fraction` of each tool curve's length left out: an opened loop, the
// control of a loop's planning. A curve keeps at least its first two points.
Loop opened_loop(const Loop& loop, double fraction = 0.5);

}  // namespace cagebench
