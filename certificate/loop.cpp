#include "cagebench/certificate/loop.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/certificate/loop_hull.hpp"
#include "cagebench/geometry/triangle_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace cagebench {

Loop plain_loop(const Polyline& closed_points) {
  if (closed_points.size() < 3) throw InputError("a loop needs at least three points");
  Loop loop;
  loop.tools.push_back(closed_points);
  if (closed_points.front() != closed_points.back()) loop.tools[0].push_back(closed_points.front());
  return loop;
}

Polyline loop_polygon(const Loop& loop) {
  Polyline polygon;
  for (const Polyline& tool : loop.tools)
    for (const Vec3& p : tool)
      if (polygon.empty() || polygon.back() != p) polygon.push_back(p);
  while (polygon.size() > 1 && polygon.back() == polygon.front()) polygon.pop_back();
  return polygon;
}

Polyline loop_points(const Loop& loop) {
  Polyline points;
  for (const Polyline& tool : loop.tools) points.insert(points.end(), tool.begin(), tool.end());
  return points;
}

namespace {

// Appends the segments of positive length of one tool curve; returns how many.
std::size_t append_segments(const Polyline& tool, std::vector<Segment>& segments) {
  const std::size_t before = segments.size();
  for (std::size_t i = 0; i + 1 < tool.size(); ++i)
    if (tool[i] != tool[i + 1]) segments.push_back({tool[i], tool[i + 1]});
  return segments.size() - before;
}

}  // namespace

std::vector<Segment> tool_segments(const Loop& loop) {
  std::vector<Segment> segments;
  for (const Polyline& tool : loop.tools) append_segments(tool, segments);
  return segments;
}

std::vector<Segment> gamma_segments(const Loop& loop) {
  std::vector<Segment> gamma;
  for (const Polyline& tool : loop.tools)
    if (append_segments(tool, gamma) == 0 && !tool.empty()) gamma.push_back({tool[0], tool[0]});
  return gamma;
}

std::vector<Segment> gap_segments(const Loop& loop) {
  std::vector<Segment> gaps;
  const std::size_t n = loop.tools.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Polyline& tool = loop.tools[i];
    const Polyline& next = loop.tools[(i + 1) % n];
    if (tool.empty() || next.empty()) continue;
    if (tool.back() != next.front()) gaps.push_back({tool.back(), next.front()});
  }
  return gaps;
}

double longest_gap(const Loop& loop) {
  double longest = 0;
  for (const Segment& gap : gap_segments(loop)) longest = std::max(longest, gap.length());
  return longest;
}

double gap_reach(const Loop& loop) {
  constexpr int kSamples = 64;
  const std::vector<Segment> gamma = gamma_segments(loop);
  const std::vector<Segment> gaps = gap_segments(loop);
  // Many gaps and segments (a loop of many short tools): distances through a hierarchy over the
  // segments (as degenerate triangles), so that the work stays near-linear.
  std::optional<TriangleBvh> hierarchy;
  if (static_cast<double>(gaps.size()) * (kSamples + 1) * static_cast<double>(gamma.size()) >
      kGapReachDirectAbove) {
    SurfaceMesh segments;
    for (const Segment& s : gamma) {
      const int first = static_cast<int>(segments.vertices.size());
      segments.vertices.push_back(s.a);
      segments.vertices.push_back(s.b);
      segments.faces.push_back({first, first + 1, first + 1});
    }
    hierarchy.emplace(segments);
  }
  const auto distance = [&](const Vec3& p) {
    return hierarchy ? std::sqrt(hierarchy->nearest(p).squared_distance)
                     : distance_to_segments(p, gamma);
  };
  double reach = 0;
  for (const Segment& gap : gaps) {
    const double length = gap.length();
    double farthest = 0;
    for (int i = 0; i <= kSamples; ++i) {
      const double t = static_cast<double>(i) / kSamples;
      farthest = std::max(farthest, distance(gap.a + t * (gap.b - gap.a)));
    }
    // Half a sample spacing, and a margin for rounding in the distances.
    const double bound = std::min(length / 2, farthest + length / (2 * kSamples));
    reach = std::max(reach, bound + 1e-9 * length);
  }
  return reach;
}

double gap_tolerance(const Loop& loop) {
  constexpr double kRelativeGapTolerance = 1e-9;
  const Polyline points = loop_points(loop);
  if (points.empty()) return 0;
  Vec3 low = points.front(), high = points.front();
  for (const Vec3& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  return kRelativeGapTolerance * (high - low).norm();
}

bool is_augmented(const Loop& loop) {
  return longest_gap(loop) > gap_tolerance(loop);
}

}  // namespace cagebench
