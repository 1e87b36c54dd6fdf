#include "cagebench/sim/cageability.hpp"

#include "cagebench/geometry/segment_distance.hpp"
#include "cagebench/robots/no_caging_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <string>

namespace cagebench {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr int kDirections = 8;               // ray directions in the mid-plane
constexpr double kMaxMotion = 2.5e-3;        // per finger-angle interval, any box point (metres)
constexpr int kMaxIntervals = 256;           // the motion bound grows instead beyond this
constexpr double kStartHalf = 0.012;         // half side of the first squares (metres)
constexpr double kLeafHalf = 1.25e-3;        // half side of the smallest squares (metres)
constexpr std::size_t kMaxSquares = 200000;  // per interval; beyond it nothing is refused
constexpr double kFigureHalf = 3e-3;         // a refused interval's figure: squares this fine,
constexpr std::size_t kFigureSquares = 400;  // or this many squares

// The palm-frame boxes and gap of one hand at one finger angle.
struct HandSection {
  std::vector<OrientedBox> boxes;
  Vec3 c1 = Vec3::Zero(), c2 = Vec3::Zero();  // the gap's end points (pad corners)
};

HandSection hand_section(const GripperModel& model, double phi) {
  GripperPose pose;
  pose.phi = phi;
  HandSection s;
  for (const LinkBox& b : link_boxes(model, pose)) s.boxes.push_back(b.box);
  const Polyline tool = caging_loop(model, pose).tools.front();
  s.c1 = tool.front();
  s.c2 = tool.back();
  return s;
}

Vec3 to_local(const OrientedBox& b, const Vec3& p) {
  return b.rotation.transpose() * (p - b.center);
}

// True when p lies deeper than `margin` inside the box.
bool deep_inside(const OrientedBox& b, const Vec3& p, double margin) {
  const Vec3 l = to_local(b, p);
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(l[i]) < b.half_extents[i] - margin)) return false;
  return true;
}

double point_box_distance(const OrientedBox& b, const Vec3& p) {
  const Vec3 l = to_local(b, p);
  Vec3 outside;
  for (int i = 0; i < 3; ++i) outside[i] = std::max(0.0, std::abs(l[i]) - b.half_extents[i]);
  return outside.norm();
}

// The box's point nearest p with every half extent reduced by `margin` (nothing when the box is
// thinner than that).
bool nearest_in_shrunk(const OrientedBox& b, const Vec3& p, double margin, Vec3& nearest) {
  const Vec3 l = to_local(b, p);
  Vec3 q;
  for (int i = 0; i < 3; ++i) {
    const double h = b.half_extents[i] - margin;
    if (!(h > 0)) return false;
    q[i] = std::clamp(l[i], -h, h);
  }
  nearest = b.center + b.rotation * q;
  return true;
}

// Where the ray o + t u (t >= 0) enters the box with half extents grown by `grow` (negative:
// shrunk); infinity when it misses it or the box vanishes.
double ray_entry(const OrientedBox& b, const Vec3& o, const Vec3& u, double grow) {
  const Vec3 lo = to_local(b, o), lu = b.rotation.transpose() * u;
  double enter = 0, leave = kInfinity;
  for (int i = 0; i < 3; ++i) {
    const double h = b.half_extents[i] + grow;
    if (!(h > 0)) return kInfinity;
    if (std::abs(lu[i]) < 1e-15) {
      if (std::abs(lo[i]) > h) return kInfinity;
      continue;
    }
    double t0 = (-h - lo[i]) / lu[i], t1 = (h - lo[i]) / lu[i];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
    if (enter > leave) return kInfinity;
  }
  return enter;
}

struct Square {
  double bound = 0;  // upper bound on dist(x, tool curves) for x in it inside the loop
  double x = 0, y = 0, half = 0;
  bool operator<(const Square& o) const { return bound < o.bound; }
};

// What a square of the mid-plane is, for every finger angle of an interval whose box points move
// at most `motion` from the section `s`.
enum class SquareKind { kOutsideLoop, kBounded };

// kOutsideLoop when no point of the square can lie inside the loop: it lies deep inside a box
// (whose inside the window never holds), or some ray from it misses every box and the gap (a
// point inside a closed curve sees the curve in every direction). Otherwise its bound: for a
// point q deep enough inside a box that it stays inside for the whole interval, and a segment
// from the square to q that cannot cross the gap, the segment leaves the loop's inside through a
// tool curve, so dist(x, tool curves) <= |x - q|; and the gap's end points lie on the tool
// curves.
SquareKind classify(const HandSection& s, double motion, const Square& sq, double& bound) {
  const Vec3 c(sq.x, sq.y, 0);
  const double r = sq.half * std::sqrt(2.0);
  const double margin = motion + r;
  for (const OrientedBox& b : s.boxes)
    if (deep_inside(b, c, margin)) return SquareKind::kOutsideLoop;
  const double far = (c - s.c1).norm() + (c - s.c2).norm() + 1.0;
  bound = kInfinity;
  for (int k = 0; k < kDirections; ++k) {
    const double angle = 2 * kPi * k / kDirections;
    const Vec3 u(std::cos(angle), std::sin(angle), 0);
    double seen = kInfinity, entry = kInfinity;
    for (const OrientedBox& b : s.boxes) {
      seen = std::min(seen, ray_entry(b, c, u, margin));
      entry = std::min(entry, ray_entry(b, c, u, -(margin * (1 + 1e-9) + 1e-12)));
    }
    if (!std::isfinite(seen) && segment_segment_distance(c, c + far * u, s.c1, s.c2) > margin)
      return SquareKind::kOutsideLoop;
    // The ray from x enters box interior at x + entry u, through no gap point.
    if (std::isfinite(entry) && segment_segment_distance(c, c + entry * u, s.c1, s.c2) > margin)
      bound = std::min(bound, entry);
  }
  // The nearest points of the boxes shrunk by the motion bound (fixed points, reached from any x of
  // the square within r more).
  for (const OrientedBox& b : s.boxes) {
    Vec3 q;
    if (!nearest_in_shrunk(b, c, motion * (1 + 1e-9) + 1e-12, q)) continue;
    if (segment_segment_distance(c, q, s.c1, s.c2) > margin)
      bound = std::min(bound, (q - c).norm() + r);
  }
  // The gap's end points are points of the tool curves.
  bound = std::min(bound, std::min((c - s.c1).norm(), (c - s.c2).norm()) + r + motion);
  return SquareKind::kBounded;
}

// Branch and bound over squares of the mid-plane: the largest bound on dist(x, tool curves) over
// points x that may lie inside the loop, refined best first; stops as soon as a smallest square
// keeps a bound of at least `epsilon` (returned, >= epsilon: not refused), or every remaining
// bound is below it and the squares are fine enough for a figure (the largest returned).
// Infinity when the work budget runs out undecided.
double window_reach_bound(const HandSection& s, double motion, double epsilon) {
  double x0 = kInfinity, x1 = -kInfinity, y0 = kInfinity, y1 = -kInfinity;
  for (const OrientedBox& b : s.boxes)
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner = b.center + b.rotation * Vec3((k & 1 ? 1 : -1) * b.half_extents.x(),
                                                       (k & 2 ? 1 : -1) * b.half_extents.y(),
                                                       (k & 4 ? 1 : -1) * b.half_extents.z());
      x0 = std::min(x0, corner.x());
      x1 = std::max(x1, corner.x());
      y0 = std::min(y0, corner.y());
      y1 = std::max(y1, corner.y());
    }
  // The loop lies in the boxes (moved by at most `motion`) and the gap between them.
  x0 -= motion;
  y0 -= motion;
  x1 += motion;
  y1 += motion;
  std::priority_queue<Square> queue;
  std::size_t squares = 0;
  auto push = [&](double x, double y, double half) {
    ++squares;
    Square sq;
    sq.x = x;
    sq.y = y;
    sq.half = half;
    if (classify(s, motion, sq, sq.bound) == SquareKind::kBounded) queue.push(sq);
  };
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / (2 * kStartHalf))));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / (2 * kStartHalf))));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      push(x0 + (2 * i + 1) * kStartHalf, y0 + (2 * j + 1) * kStartHalf, kStartHalf);
  while (!queue.empty()) {
    const Square top = queue.top();
    if (top.half <= kLeafHalf) return top.bound;
    // Refused: refined on only while the squares are coarse, for a tighter figure.
    if (top.bound < epsilon && (top.half <= kFigureHalf || squares > kFigureSquares))
      return top.bound;
    if (squares > kMaxSquares) return top.bound < epsilon ? top.bound : kInfinity;
    queue.pop();
    const double h = top.half / 2;
    for (int k = 0; k < 4; ++k) push(top.x + (k & 1 ? h : -h), top.y + (k & 2 ? h : -h), h);
  }
  return 0;  // no point of the plane can lie inside the loop
}

}  // namespace

double box_speed_bound(const GripperModel& model) {
  std::map<std::string, const GripperJoint*> joint_of_child;
  for (const GripperJoint& j : model.joints) joint_of_child[j.child] = &j;
  double speed = 0;
  for (const GripperLink& link : model.links)
    for (const BoxPart& box : link.boxes) {
      double corner = 0;  // the farthest corner's distance from its link's origin
      for (int k = 0; k < 8; ++k)
        corner = std::max(corner, (box.center + Vec3((k & 1 ? 1 : -1) * box.half_extents.x(),
                                                     (k & 2 ? 1 : -1) * box.half_extents.y(),
                                                     (k & 4 ? 1 : -1) * box.half_extents.z()))
                                      .norm());
      // Walking up the chain, `reach` bounds the corner's distance from the current joint's
      // origin: the offsets of the joints below it plus the corner's own.
      double reach = corner, v = 0;
      std::string at = link.name;
      for (std::size_t guard = 0; guard <= model.joints.size(); ++guard) {
        const auto it = joint_of_child.find(at);
        if (it == joint_of_child.end()) break;
        const GripperJoint& j = *it->second;
        if (j.type == JointType::kRevolute) v += std::abs(j.multiplier) * reach;
        if (j.type == JointType::kPrismatic) {
          // The child slides at |multiplier| per unit of phi, and by at most |q| from the joint.
          v += std::abs(j.multiplier);
          reach +=
              std::abs(j.multiplier) * std::max(std::abs(model.phi_min), std::abs(model.phi_max)) +
              std::abs(j.offset);
        }
        reach += j.origin.translation().norm();
        at = j.parent;
      }
      speed = std::max(speed, v);
    }
  return speed;
}

Cageability check_cageability(const GripperModel& model, double epsilon, int hands) {
  Cageability c;
  c.epsilon = epsilon;
  if (hands != 1 || !(epsilon > 0)) return c;
  const double span = model.phi_max - model.phi_min;
  const double speed = box_speed_bound(model);
  const int intervals =
      std::clamp(static_cast<int>(std::ceil(speed * span / (2 * kMaxMotion))), 1, kMaxIntervals);
  const double half_width = span / (2 * intervals);
  // Every box point moves at most `motion` from its place at the interval's middle angle.
  const double motion = speed * half_width * (1 + 1e-9) + 1e-12;
  double window_reach = 0, gap_reach = kInfinity, gap_length = kInfinity;
  bool window_refused_all = true;
  for (int i = 0; i < intervals; ++i) {
    const double phi = model.phi_min + (2 * i + 1) * half_width;
    std::optional<HandSection> section;
    try {
      section = hand_section(model, phi);
    } catch (const NoCagingLoop&) {
      // No window at the middle angle: nothing is known of the interval's other angles, so
      // nothing is ruled out.
      c.verdict = CageabilityVerdict::kPossible;
      return c;
    }
    const HandSection& s = *section;
    // The gap's middle stays within `motion` of its place, the tool curves within the boxes
    // grown by `motion`: its distance to them is at least the distance to the boxes less both.
    const Vec3 middle = 0.5 * (s.c1 + s.c2);
    double to_boxes = kInfinity;
    for (const OrientedBox& b : s.boxes)
      to_boxes = std::min(to_boxes, point_box_distance(b, middle));
    const double reach_low = std::max(0.0, to_boxes - 2 * motion);
    const double gap_low = std::max(0.0, (s.c1 - s.c2).norm() - 2 * motion);
    const bool gap_refused = reach_low >= epsilon;
    const double window = window_reach_bound(s, motion, epsilon);
    const bool window_refused = window < epsilon;
    if (!gap_refused && !window_refused) {
      c.verdict = CageabilityVerdict::kPossible;
      return c;
    }
    if (window_refused) window_reach = std::max(window_reach, window);
    if (!window_refused) {
      window_refused_all = false;
      gap_reach = std::min(gap_reach, reach_low);
      gap_length = std::min(gap_length, gap_low);
    }
  }
  c.verdict =
      window_refused_all ? CageabilityVerdict::kWindowTooSmall : CageabilityVerdict::kGapTooWide;
  c.window_reach = window_reach;
  c.gap_reach = gap_reach;
  c.gap = std::isfinite(gap_length) ? gap_length : 0;
  return c;
}

Cageability check_loop_size(FeatureKind feature, double epsilon, double d) {
  Cageability c;
  c.feature = feature;
  c.epsilon = epsilon;
  c.d = d;
  if (!(epsilon > 0)) return c;
  // rho(l) >= epsilon for a neck (the reach version is never harder than diam(S(l)) < d);
  // diam(S(l)) >= sqrt(8/3) epsilon for a fork.
  c.loop_size = feature == FeatureKind::kNeck ? epsilon : std::sqrt(8.0 / 3.0) * epsilon;
  // Without a claimed d the certificate measures its own: nothing is ruled out.
  c.verdict = !(d > 0) || d > c.loop_size ? CageabilityVerdict::kPossible
                                          : CageabilityVerdict::kLoopTooWide;
  return c;
}

Cageability check_cageability(const GripperModel& model, FeatureKind feature, double epsilon,
                              double d, int hands) {
  Cageability size = check_loop_size(feature, epsilon, d);
  if (hands != 1 && hands != 2) size.verdict = CageabilityVerdict::kNotChecked;
  if (hands != 1 || size.ruled_out() || size.verdict == CageabilityVerdict::kNotChecked)
    return size;
  Cageability c = check_cageability(model, epsilon, hands);
  c.feature = feature;
  c.d = d;
  c.loop_size = size.loop_size;
  return c;
}

}  // namespace cagebench
