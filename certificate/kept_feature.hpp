#pragma once
// The part of a partially deformable object that Theorems 1 and 2 keep rigid: a neck's or a double
// fork path's thickness-preserving core, and a neck's wide parts.

#include "cagebench/geometry/types.hpp"

namespace cagebench {

// A feature that the deformable object keeps (Definitions 16, 17, 19): material within
// `thickness` of `path` moves rigidly (the thickness-preserving core), and material within
// `end_radius` of the path's two end points too (the wide parts of a neck, whose size must stay at
// least end_radius). A neck is {path, epsilon, d}; each path of a double fork is {p, epsilon, 0}.
struct KeptFeature {
  Polyline path;
  double thickness = 0;
  double end_radius = 0;
};

}  // namespace cagebench
