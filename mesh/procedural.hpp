#pragma once
// Procedural objects with known feature sizes: closed, outward-oriented, self-intersection-free
// triangle meshes in metres, with their analytic sizes recorded for tests.

#include "cagebench/geometry/types.hpp"

#include <map>
#include <string>
#include <vector>

namespace cagebench {

struct ProceduralObject {
  std::string recipe;  // "dumbbell", "goblet", ...
  SurfaceMesh mesh;
  double analytic_volume = 0;           // of the exact solid the mesh approximates
  std::map<std::string, double> sizes;  // analytic feature sizes, e.g. "neck_radius", "wide_radius"
  std::map<std::string, double> params;  // every parameter used, defaults filled in
};

// The recipes make_procedural knows, in a fixed order.
std::vector<std::string> procedural_recipes();

// The parameters of a recipe with their defaults (metres), e.g. dumbbell: R = 0.05 (ball
// radius), r = 0.015 (bar radius), L = 0.1 (bar length between the balls' surfaces).
std::map<std::string, double> procedural_defaults(const std::string& recipe);

// Builds recipe `recipe` with `params` (missing ones take their defaults) at `resolution`
// (segments around a full turn; 0 = the recipe's default, 64). The object stands on z = 0, its
// body centred on the z axis (the axis of the solids of revolution): one closed, outward,
// self-intersection-free surface in metres (recipes, parameters and sizes: scenes/README.md).
// Throws InputError for an unknown recipe, an unknown parameter or a value outside the recipe's
// valid range.
ProceduralObject make_procedural(const std::string& recipe,
                                 const std::map<std::string, double>& params = {},
                                 int resolution = 0);

}  // namespace cagebench
