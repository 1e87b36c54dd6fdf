#include "cagebench/geometry/triangle_bvh.hpp"

#include "cagebench/geometry/distance.hpp"
#include "cagebench/geometry/segment_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cagebench {
namespace {

constexpr int kLeafSize = 4;
constexpr int kMaxSahDepth = 48;
constexpr int kStackSize = kMaxSahDepth + 34;  // median splits halve: 2^32 triangles at most

// Visits the hierarchy's leaves depth-first, the child of the lower bound first, skipping every
// node whose lower bound `bound(node)` is not below `best` (which the visits lower as they find
// nearer triangles). `leaf(node)` visits a leaf's triangles and returns true to end the search.
template <class Node, class Bound, class Leaf>
void search_lowest_first(const std::vector<Node>& nodes, const double& best, Bound&& bound,
                         Leaf&& leaf) {
  struct Entry {
    int node;
    double lower;
  };
  Entry stack[kStackSize];
  int top = 0;
  stack[top++] = {0, bound(nodes[0])};
  while (top > 0) {
    const Entry e = stack[--top];
    if (!(e.lower < best)) continue;
    const Node& node = nodes[e.node];
    if (node.count > 0) {
      if (leaf(node)) return;
      continue;
    }
    const int left = node.first;
    const double dl = bound(nodes[left]);
    const double dr = bound(nodes[left + 1]);
    // The lower bound goes on top of the stack.
    if (dl <= dr) {
      if (dr < best) stack[top++] = {left + 1, dr};
      if (dl < best) stack[top++] = {left, dl};
    } else {
      if (dl < best) stack[top++] = {left, dl};
      if (dr < best) stack[top++] = {left + 1, dr};
    }
  }
}

}  // namespace

TriangleBvh::TriangleBvh(const SurfaceMesh& surface) {
  const int n = static_cast<int>(surface.faces.size());
  if (n == 0) return;
  std::vector<std::array<double, 3>> centroid(n);
  for (int i = 0; i < n; ++i) {
    const auto& f = surface.faces[i];
    const Vec3 m = (surface.vertices[f[0]] + surface.vertices[f[1]] + surface.vertices[f[2]]) / 3;
    centroid[i] = {m.x(), m.y(), m.z()};
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  corners_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& f = surface.faces[i];
    corners_[i] = {surface.vertices[f[0]], surface.vertices[f[1]], surface.vertices[f[2]]};
  }
  nodes_.reserve(2 * static_cast<std::size_t>(n));
  nodes_.push_back({});
  std::vector<std::array<double, 6>> boxes_of_faces(n);
  for (int i = 0; i < n; ++i) {
    const auto& t = corners_[i];
    for (int k = 0; k < 3; ++k) {
      boxes_of_faces[i][k] = std::min({t[0][k], t[1][k], t[2][k]});
      boxes_of_faces[i][3 + k] = std::max({t[0][k], t[1][k], t[2][k]});
    }
  }
  build(0, 0, n, 0, centroid, order, boxes_of_faces);
  // Triangles in leaf order, so that a leaf's triangles are contiguous.
  std::vector<std::array<Vec3, 3>> sorted(n);
  for (int slot = 0; slot < n; ++slot) sorted[slot] = corners_[order[slot]];
  corners_ = std::move(sorted);
  triangle_index_ = std::move(order);
  slot_of_triangle_.assign(n, 0);
  for (int slot = 0; slot < n; ++slot) slot_of_triangle_[triangle_index_[slot]] = slot;
}

void TriangleBvh::build(int node, int begin, int end, int depth,
                        std::vector<std::array<double, 3>>& centroid, std::vector<int>& order,
                        const std::vector<std::array<double, 6>>& boxes_of_faces) {
  // corners_ is still in face order here; order[begin, end) are the node's faces.
  double lo[3], hi[3], clo[3], chi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = clo[k] = std::numeric_limits<double>::infinity();
    hi[k] = chi[k] = -std::numeric_limits<double>::infinity();
  }
  for (int i = begin; i < end; ++i) {
    const auto& box = boxes_of_faces[order[i]];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], box[k]);
      hi[k] = std::max(hi[k], box[3 + k]);
    }
    for (int k = 0; k < 3; ++k) {
      clo[k] = std::min(clo[k], centroid[order[i]][k]);
      chi[k] = std::max(chi[k], centroid[order[i]][k]);
    }
  }
  Node& self = nodes_[node];
  std::copy(lo, lo + 3, self.lo);
  std::copy(hi, hi + 3, self.hi);
  {
    Vec3 normal = Vec3::Zero();
    for (int i = begin; i < end; ++i) {
      const auto& t = corners_[order[i]];
      normal += (t[1] - t[0]).cross(t[2] - t[0]);
    }
    normal = normal.norm() > 0 ? Vec3(normal.normalized()) : Vec3::UnitZ();
    const Vec3 centre(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
    double slab_min = std::numeric_limits<double>::infinity();
    double slab_max = -slab_min, radius2 = 0;
    for (int i = begin; i < end; ++i) {
      for (const Vec3& v : corners_[order[i]]) {
        const double s = normal.dot(v);
        slab_min = std::min(slab_min, s);
        slab_max = std::max(slab_max, s);
        const Vec3 w = v - centre;
        radius2 = std::max(radius2, (w - normal.dot(w) * normal).squaredNorm());
      }
    }
    for (int k = 0; k < 3; ++k) {
      self.normal[k] = normal[k];
      self.centre[k] = centre[k];
    }
    self.slab_min = slab_min;
    self.slab_max = slab_max;
    self.radius = std::sqrt(radius2);
  }
  if (end - begin <= kLeafSize) {
    self.first = begin;
    self.count = end - begin;
    return;
  }
  // Binned surface-area heuristic: the split plane (among kBins - 1 per axis) that minimises
  // the children's box areas weighted by their triangle counts; the median when all centroids
  // fall in one bin.
  constexpr int kBins = 16;
  struct Bin {
    double lo[3], hi[3];
    int count;
  };
  auto empty_bin = [] {
    Bin b{};
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::numeric_limits<double>::infinity();
      b.hi[k] = -std::numeric_limits<double>::infinity();
    }
    return b;
  };
  auto merge = [](Bin& into, const Bin& b) {
    for (int k = 0; k < 3; ++k) {
      into.lo[k] = std::min(into.lo[k], b.lo[k]);
      into.hi[k] = std::max(into.hi[k], b.hi[k]);
    }
    into.count += b.count;
  };
  auto area = [](const Bin& b) {
    if (b.count == 0) return 0.0;
    const double x = b.hi[0] - b.lo[0], y = b.hi[1] - b.lo[1], z = b.hi[2] - b.lo[2];
    return x * y + y * z + z * x;
  };
  auto bin_of = [&](int face, int axis) {
    const double extent = chi[axis] - clo[axis];
    const int b = static_cast<int>(kBins * (centroid[face][axis] - clo[axis]) / extent);
    return std::clamp(b, 0, kBins - 1);
  };
  double best_cost = std::numeric_limits<double>::infinity();
  int best_axis = -1, best_split = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(chi[axis] > clo[axis])) continue;
    Bin bins[kBins];
    for (Bin& b : bins) b = empty_bin();
    for (int i = begin; i < end; ++i) {
      Bin& b = bins[bin_of(order[i], axis)];
      const auto& box = boxes_of_faces[order[i]];
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], box[k]);
        b.hi[k] = std::max(b.hi[k], box[3 + k]);
      }
      ++b.count;
    }
    double right_area[kBins];
    int right_count[kBins];
    Bin right = empty_bin();
    for (int b = kBins - 1; b > 0; --b) {
      merge(right, bins[b]);
      right_area[b] = area(right);
      right_count[b] = right.count;
    }
    Bin left = empty_bin();
    for (int split = 1; split < kBins; ++split) {
      merge(left, bins[split - 1]);
      if (left.count == 0 || right_count[split] == 0) continue;
      const double cost = area(left) * left.count + right_area[split] * right_count[split];
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_split = split;
      }
    }
  }
  int middle;
  // From depth kMaxSahDepth on only median splits, so that the depth (and the query stack) stays
  // below kMaxSahDepth + log2(triangles) whatever the input.
  if (best_axis >= 0 && depth < kMaxSahDepth) {
    middle = static_cast<int>(
        std::stable_partition(order.begin() + begin, order.begin() + end,
                              [&](int face) { return bin_of(face, best_axis) < best_split; }) -
        order.begin());
  } else {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    middle = begin + (end - begin) / 2;
    // Ties by face index, so that the hierarchy does not depend on the standard library.
    std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                     [&](int a, int b) {
                       return centroid[a][axis] < centroid[b][axis] ||
                              (centroid[a][axis] == centroid[b][axis] && a < b);
                     });
  }
  const int left = static_cast<int>(nodes_.size());
  nodes_[node].first = left;
  nodes_[node].count = 0;
  nodes_.push_back({});
  nodes_.push_back({});
  build(left, begin, middle, depth + 1, centroid, order, boxes_of_faces);
  build(left + 1, middle, end, depth + 1, centroid, order, boxes_of_faces);
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3& q) const {
  return nearest(q, -1);
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3& q, int hint) const {
  Nearest best;
  best.squared_distance = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  int best_slot = -1;
  auto visit = [&](int slot) {
    const auto& t = corners_[slot];
    const Vec3 c = closest_point_on_triangle(q, t[0], t[1], t[2]);
    const double d2 = (c - q).squaredNorm();
    if (d2 < best.squared_distance) {
      best.point = c;
      best.squared_distance = d2;
      best_slot = slot;
    }
  };
  const double qx = q.x(), qy = q.y(), qz = q.z();
  auto box_d2 = [&](const Node& node) {
    const double gx = std::max({node.lo[0] - qx, qx - node.hi[0], 0.0});
    const double gy = std::max({node.lo[1] - qy, qy - node.hi[1], 0.0});
    const double gz = std::max({node.lo[2] - qz, qz - node.hi[2], 0.0});
    return gx * gx + gy * gy + gz * gz;
  };
  // The larger of the box and the puck distances (the puck only when the box does not prune),
  // shrunk by a relative 1e-12 so that rounding never prunes a nearer triangle.
  auto bound = [&](const Node& node) {
    const double box = box_d2(node);
    if (!(box < best.squared_distance)) return box;
    const double s = node.normal[0] * qx + node.normal[1] * qy + node.normal[2] * qz;
    const double axial = std::max({node.slab_min - s, s - node.slab_max, 0.0});
    const double vx = qx - node.centre[0], vy = qy - node.centre[1], vz = qz - node.centre[2];
    const double a = node.normal[0] * vx + node.normal[1] * vy + node.normal[2] * vz;
    const double wx = vx - a * node.normal[0], wy = vy - a * node.normal[1],
                 wz = vz - a * node.normal[2];
    const double lateral = std::max(std::sqrt(wx * wx + wy * wy + wz * wz) - node.radius, 0.0);
    return std::max(box, (1 - 1e-12) * (axial * axial + lateral * lateral));
  };
  if (hint >= 0 && hint < static_cast<int>(slot_of_triangle_.size()))
    visit(slot_of_triangle_[hint]);
  search_lowest_first(nodes_, best.squared_distance, bound, [&](const Node& node) {
    for (int slot = node.first; slot < node.first + node.count; ++slot) visit(slot);
    return false;
  });
  best.triangle = best_slot >= 0 ? triangle_index_[best_slot] : -1;
  return best;
}

double TriangleBvh::segment_distance(const Vec3& a, const Vec3& b, double upper) const {
  if (nodes_.empty()) return std::numeric_limits<double>::infinity();
  // Pad the caller's bound so that its rounding cannot cut off the true distance.
  double best2 = std::isfinite(upper) ? std::pow(upper * (1 + 1e-9) + 1e-300, 2)
                                      : std::numeric_limits<double>::infinity();
  const Vec3 middle = 0.5 * (a + b);
  const double half_length = 0.5 * (b - a).norm();
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::min(a[k], b[k]), hi[k] = std::max(a[k], b[k]);
  // The larger of two lower bounds on the squared distance from a node's box to the segment:
  // the gap between the box and the segment's box, and the midpoint's distance to the box less
  // half the segment's length; shrunk by a relative 1e-12 against rounding.
  auto bound = [&](const Node& node) {
    double gap2 = 0, mid2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double g = std::max({node.lo[k] - hi[k], lo[k] - node.hi[k], 0.0});
      const double m = std::max({node.lo[k] - middle[k], middle[k] - node.hi[k], 0.0});
      gap2 += g * g;
      mid2 += m * m;
    }
    const double reach = std::max(std::sqrt(mid2) - half_length, 0.0);
    return (1 - 1e-12) * std::max(gap2, reach * reach);
  };
  search_lowest_first(nodes_, best2, bound, [&](const Node& node) {
    for (int slot = node.first; slot < node.first + node.count; ++slot) {
      const auto& t = corners_[slot];
      best2 = std::min(best2, segment_triangle_squared_distance(a, b, t[0], t[1], t[2]));
    }
    return best2 == 0;  // the segment passes through a triangle
  });
  return std::sqrt(best2);
}

namespace {

// The lateral distance from the origin to the part of triangle (a, b, c) (given relative to the
// query centre) with |n.x| <= h: the triangle is clipped to the slab (a convex polygon), projected
// on the plane n.x = 0 with the orthonormal basis (e1, e2), and the distance from the origin to
// that convex polygon is taken. Infinity when the triangle misses the slab.
double slab_triangle_lateral(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n,
                             const Vec3& e1, const Vec3& e2, double h) {
  // Clip by n.x <= h, then by -n.x <= h (Sutherland-Hodgman; at most 5 corners).
  Vec3 poly[8], next[8];
  int count = 3;
  poly[0] = a, poly[1] = b, poly[2] = c;
  for (int side = 0; side < 2 && count > 0; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    int out = 0;
    for (int i = 0; i < count; ++i) {
      const Vec3& p = poly[i];
      const Vec3& q = poly[(i + 1) % count];
      const double fp = sign * n.dot(p) - h, fq = sign * n.dot(q) - h;
      if (fp <= 0) next[out++] = p;
      if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) next[out++] = p + (fp / (fp - fq)) * (q - p);
    }
    count = out;
    for (int i = 0; i < count; ++i) poly[i] = next[i];
  }
  if (count == 0) return std::numeric_limits<double>::infinity();
  double x[8], y[8];
  for (int i = 0; i < count; ++i) x[i] = e1.dot(poly[i]), y[i] = e2.dot(poly[i]);
  // Inside a polygon of positive area: every edge turns the same way around the origin.
  double area = 0;
  bool positive = true, negative = true;
  double best2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const int j = (i + 1) % count;
    const double ex = x[j] - x[i], ey = y[j] - y[i];
    const double cross = ex * (-y[i]) - ey * (-x[i]);  // edge x (origin - corner)
    positive = positive && cross >= 0;
    negative = negative && cross <= 0;
    area += x[i] * y[j] - x[j] * y[i];
    const double len2 = ex * ex + ey * ey;
    double t = len2 > 0 ? -(x[i] * ex + y[i] * ey) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double dx = x[i] + t * ex, dy = y[i] + t * ey;
    best2 = std::min(best2, dx * dx + dy * dy);
  }
  if (area != 0 && (positive || negative)) return 0;
  return std::sqrt(best2);
}

}  // namespace

double TriangleBvh::slab_lateral_distance(const Vec3& c, const Vec3& n, double half_thickness,
                                          double stop_below) const {
  double best = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  const Vec3 e1 = n.unitOrthogonal();
  const Vec3 e2 = n.cross(e1);
  const double h = half_thickness, h2 = h * h;
  const double level = n.dot(c);
  // A node is skipped when its box misses the slab, or when its box is so far from c that every
  // point of it in the slab lies laterally at least `best` away: lateral^2 >= |x - c|^2 - h^2.
  // The bound is shrunk by a relative 1e-12 so that rounding never skips a nearer triangle.
  auto bound = [&](const Node& node) {
    double centre = 0, extent = 0, d2 = 0;
    for (int k = 0; k < 3; ++k) {
      centre += n[k] * 0.5 * (node.lo[k] + node.hi[k]);
      extent += std::abs(n[k]) * 0.5 * (node.hi[k] - node.lo[k]);
      const double g = std::max({node.lo[k] - c[k], c[k] - node.hi[k], 0.0});
      d2 += g * g;
    }
    const double slack = 1e-12 * (std::abs(level) + extent + h);
    if (centre - extent > level + h + slack || centre + extent < level - h - slack)
      return std::numeric_limits<double>::infinity();
    return (1 - 1e-12) * std::sqrt(std::max(0.0, d2 - h2));
  };
  search_lowest_first(nodes_, best, bound, [&](const Node& node) {
    for (int slot = node.first; slot < node.first + node.count; ++slot) {
      const auto& t = corners_[slot];
      best = std::min(best, slab_triangle_lateral(t[0] - c, t[1] - c, t[2] - c, n, e1, e2, h));
    }
    return best < stop_below;
  });
  return best;
}

}  // namespace cagebench
