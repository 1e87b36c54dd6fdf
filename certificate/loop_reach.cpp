#include "cagebench/certificate/loop_reach.hpp"

#include "cagebench/base/error.hpp"

#include <algorithm>
#include <optional>

namespace cagebench {
namespace {

// Appends the simplification of tool[first..last] to `out` (without tool[first], which is
// already there), tracking the largest distance of a dropped point to its chord.
void simplify_run(const Polyline& tool, std::size_t first, std::size_t last, double tolerance,
                  Polyline& out, double& error) {
  double farthest = 0;
  for (std::size_t k = first + 1; k < last && farthest <= tolerance; ++k)
    farthest = std::max(farthest, point_segment_distance(tool[k], tool[first], tool[last]));
  if (farthest <= tolerance) {
    error = std::max(error, farthest);
    out.push_back(tool[last]);
    return;
  }
  const std::size_t middle = first + (last - first) / 2;
  simplify_run(tool, first, middle, tolerance, out, error);
  simplify_run(tool, middle, last, tolerance, out, error);
}

}  // namespace

SimplifiedTools simplify_tools(const std::vector<Polyline>& tools, double tolerance) {
  SimplifiedTools result;
  double scale = 0;
  for (const Polyline& tool : tools) {
    Polyline simple;
    if (tool.size() <= 2) {
      simple = tool;
    } else {
      simple.push_back(tool.front());
      simplify_run(tool, 0, tool.size() - 1, tolerance, simple, result.error);
    }
    for (const Vec3& p : tool) scale = std::max(scale, p.cwiseAbs().maxCoeff());
    result.tools.push_back(std::move(simple));
  }
  // Distances are computed in floating point: a margin well above their rounding.
  result.error += 1e-12 * scale;
  return result;
}

ReachBound loop_reach_bound(const Loop& loop, const LoopHull& hull, double tolerance,
                            double decide) {
  const std::vector<Segment> gamma = gamma_segments(loop);
  if (gamma.size() <= kReachSimplifyAbove || !(tolerance > 0))
    return hull.reach_bound(gamma, tolerance, decide);
  const SimplifiedTools simple = simplify_tools(loop.tools, tolerance / 8);
  const Loop simple_loop{simple.tools};
  const std::vector<Segment> simple_gamma = gamma_segments(simple_loop);
  if (simple_gamma.size() >= gamma.size()) return hull.reach_bound(gamma, tolerance, decide);
  std::optional<LoopHull> inner;
  try {
    inner.emplace(loop_points(simple_loop));
  } catch (const InputError&) {  // the kept points span no plane: bound the loop as it is
    return hull.reach_bound(gamma, tolerance, decide);
  }
  const double margin = 2 * simple.error;
  const double inner_decide = decide > margin ? decide - margin : -1;
  ReachBound bound = inner->reach_bound(simple_gamma, tolerance / 2, inner_decide);
  bound.upper += margin;
  bound.lower = std::max(0.0, bound.lower - simple.error);
  return bound;
}

}  // namespace cagebench
