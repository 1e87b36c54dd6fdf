#include "cagebench/sim/synthesis.hpp"

#include "cagebench/geometry/random.hpp"
#include "cagebench/robots/no_caging_loop.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace cagebench {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Two unit vectors spanning the plane orthogonal to the unit vector e.
std::pair<Vec3, Vec3> orthogonal_basis(const Vec3& e) {
  const Vec3 helper = std::abs(e.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = e.cross(helper).normalized();
  return {u, e.cross(u)};
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// One hand: collision-free start, approach along v1 until contact, close until contact.
std::optional<GripperPose> approach_and_close(GripperWorld& world, const Vec3& v1, const Vec3& v2,
                                              const Vec3& target, const SynthesisOptions& options,
                                              AttemptOutcome& why) {
  const auto start =
      collision_free_eef_position(world, v1, v2, target, options.standoff, options.max_approach);
  if (!start) {
    why = AttemptOutcome::kNoFreeStart;
    return std::nullopt;
  }
  const MotionResult moved =
      move_until_collision(world, *start, v1, options.max_approach, options.resolution);
  if (!moved.contact) {
    why = AttemptOutcome::kNoContact;
    return std::nullopt;
  }
  return close_until_collision(world, moved.pose, options.resolution).pose;
}

// Ends an attempt whose hands were placed (a.poses, one per hand, or fewer when `why` says why
// a hand could not be placed): refuses penetration and overlapping hands, reads the loop off the
// hands and verifies it, records the attempt; true if caged.
bool finish_attempt(GripperWorld& world, Attempt& a, std::size_t hands, AttemptOutcome why,
                    const LoopVerifier& verify, const SynthesisOptions& options,
                    SynthesisResult& result) {
  if (a.poses.size() == hands) {
    if (a.penetration > options.max_penetration) {
      why = AttemptOutcome::kPenetration;
    } else if (a.poses.size() == 2 && grippers_overlap(world.model(), a.poses[0], a.poses[1])) {
      why = AttemptOutcome::kHandsCollide;
    } else {
      try {
        const Loop loop = a.poses.size() == 1
                              ? caging_loop(world.model(), a.poses[0])
                              : two_hand_loop(world.model(), a.poses[0], a.poses[1]);
        why = verify(loop) ? AttemptOutcome::kCaged : AttemptOutcome::kNotVerified;
        if (why == AttemptOutcome::kCaged) {
          result.caged = true;
          result.poses = a.poses;
          result.loop = loop;
        }
      } catch (const NoCagingLoop&) {
        why = AttemptOutcome::kNoCagingLoop;
      }
    }
  }
  a.outcome = why;
  if (options.clock) a.end_ms = options.clock();
  result.attempts.push_back(a);
  return result.caged;
}

// Runs one attempt with one approach (v1, v2, target) per hand and records it; true if caged.
bool attempt(GripperWorld& world, const std::vector<Vec3>& v1, const std::vector<Vec3>& v2,
             const std::vector<Vec3>& targets, std::size_t site, int trial,
             const LoopVerifier& verify, const SynthesisOptions& options, SynthesisResult& result) {
  Attempt a;
  a.site = site;
  a.trial = trial;
  a.v1 = v1;
  a.v2 = v2;
  AttemptOutcome why = AttemptOutcome::kCaged;
  // A later hand moves in a world holding the earlier hands' final boxes as obstacles.
  std::vector<LinkBox> placed_hands;
  for (std::size_t h = 0; h < v1.size(); ++h) {
    world.set_obstacles(placed_hands);
    const auto pose = approach_and_close(world, v1[h], v2[h], targets[h], options, why);
    if (!pose) break;
    a.poses.push_back(*pose);
    a.penetration = std::max(a.penetration, penetration_depth(world, *pose));
    const auto boxes = link_boxes(world.model(), *pose);
    placed_hands.insert(placed_hands.end(), boxes.begin(), boxes.end());
  }
  world.set_obstacles({});
  return finish_attempt(world, a, v1.size(), why, verify, options, result);
}

bool same_point(const Vec3& a, const Vec3& b) {
  return (a - b).norm() <= 1e-12;
}

bool contains_point(const Polyline& pts, const Vec3& p) {
  for (const Vec3& q : pts)
    if (same_point(p, q)) return true;
  return false;
}

// The unit normal of the least-squares plane through the points (smallest principal axis).
Vec3 mean_plane_normal(const Polyline& points, const Vec3& centre) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) scatter += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  return solver.eigenvectors().col(0).normalized();
}

// Approach of Algorithm 4 at vertex i of a closed loop: V1 from v towards the loop's centre
// projected into the plane through v with the given normal, V2 orthogonal to V1 in that plane,
// and the projected centre as the target; nothing when v is at the centre.
std::optional<std::array<Vec3, 3>> loop_vertex_approach(const Polyline& loop, const Vec3& centre,
                                                        const Vec3& normal, std::size_t i) {
  const Vec3& v = loop[i];
  const Vec3 projected = centre - (centre - v).dot(normal) * normal;
  const Vec3 v1 = projected - v;
  if (v1.norm() < 1e-9) return std::nullopt;
  return std::array<Vec3, 3>{v1.normalized(), normal.cross(v1).normalized(), projected};
}

}  // namespace

std::vector<std::pair<Vec3, Vec3>> cageable_edges(const Polyline& p, const Polyline& p_prime) {
  std::vector<std::pair<Vec3, Vec3>> edges;
  if (p_prime.empty()) {
    for (std::size_t i = 0; i + 1 < p.size(); ++i) edges.emplace_back(p[i], p[i + 1]);
    return edges;
  }
  Polyline shared;
  for (const Vec3& q : p)
    if (contains_point(p_prime, q) && !contains_point(shared, q)) shared.push_back(q);
  auto add = [&](const Vec3& a, const Vec3& b) {
    for (const auto& [x, y] : edges)
      if ((same_point(x, a) && same_point(y, b)) || (same_point(x, b) && same_point(y, a))) return;
    edges.emplace_back(a, b);
  };
  // Edges of p that are also edges of p_prime: both end points shared and adjacent in p_prime.
  auto is_edge_of = [](const Polyline& path, const Vec3& a, const Vec3& b) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      if ((same_point(path[i], a) && same_point(path[i + 1], b)) ||
          (same_point(path[i], b) && same_point(path[i + 1], a)))
        return true;
    return false;
  };
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (is_edge_of(p_prime, p[i], p[i + 1])) add(p[i], p[i + 1]);
  for (const Polyline* path : {&p, &p_prime})
    for (std::size_t i = 0; i + 1 < path->size(); ++i) {
      const bool a_in = contains_point(shared, (*path)[i]);
      const bool b_in = contains_point(shared, (*path)[i + 1]);
      if (a_in != b_in) add((*path)[i], (*path)[i + 1]);
    }
  return edges;
}

bool search_must_stop(const SynthesisOptions& options, SynthesisResult& result) {
  if (result.stopped()) return true;
  if (options.max_attempts > 0 && result.attempts.size() >= options.max_attempts)
    result.stop = SearchStop::kAttemptBudget;
  else if (options.stop && options.stop())
    result.stop = SearchStop::kStopCondition;
  return result.stopped();
}

bool cage_around_edge(GripperWorld& world, const Vec3& a, const Vec3& b, std::size_t site,
                      const LoopVerifier& verify, const SynthesisOptions& options,
                      std::mt19937_64& rng, SynthesisResult& result) {
  if ((b - a).norm() < 1e-12) return false;
  const Vec3 e = (b - a).normalized();
  const Vec3 middle = 0.5 * (a + b);
  const auto [u, w] = orthogonal_basis(e);
  const double spread = kPi - options.min_hand_angle;  // second hand: pi +- spread
  for (int trial = 0; trial < options.tries_per_edge; ++trial) {
    if (search_must_stop(options, result)) return false;
    std::vector<Vec3> v1, v2, targets;
    const double theta = 2 * kPi * uniform01(rng);
    v1.push_back(std::cos(theta) * u + std::sin(theta) * w);
    if (options.hands == 2) {
      // Every other try puts the second hand exactly opposite the first, where the fingertips
      // of both hands meet and the joins of the two-hand loop are shortest.
      const double offset = spread * (2 * uniform01(rng) - 1);
      const double theta_b = theta + kPi + (trial % 2 == 0 ? 0.0 : offset);
      v1.push_back(std::cos(theta_b) * u + std::sin(theta_b) * w);
    }
    for (const Vec3& d : v1) {
      v2.push_back(e.cross(d));
      targets.push_back(chord_middle(world, middle, v2.back()));
    }
    if (attempt(world, v1, v2, targets, site, trial, verify, options, result)) return true;
  }
  return false;
}

Vec3 closed_window_centre(const GripperModel& model) {
  GripperPose closed;
  closed.phi = model.phi_min;
  Eigen::AlignedBox3d box;
  try {
    for (const Polyline& curve : caging_loop(model, closed).tools)
      for (const Vec3& p : curve) box.extend(p);
  } catch (const NoCagingLoop&) {
    return Vec3::Zero();
  }
  if (box.isEmpty()) return Vec3::Zero();
  Vec3 centre = box.center();
  centre.z() = 0;
  return centre;
}

bool cage_through_handle(GripperWorld& world, const Vec3& a, const Vec3& b, std::size_t site,
                         const LoopVerifier& verify, const SynthesisOptions& options,
                         std::mt19937_64& rng, SynthesisResult& result) {
  if (options.hands != 1) return cage_around_edge(world, a, b, site, verify, options, rng, result);
  if ((b - a).norm() < 1e-12) return false;
  const Vec3 e = (b - a).normalized();
  const Vec3 middle = 0.5 * (a + b);
  const auto [u, w] = orthogonal_basis(e);
  const Vec3 window_centre = closed_window_centre(world.model());
  for (int trial = 0; trial < options.tries_per_edge; ++trial) {
    if (search_must_stop(options, result)) return false;
    const double theta = 2 * kPi * uniform01(rng);
    const Vec3 v1 = std::cos(theta) * u + std::sin(theta) * w;
    const Vec3 v2 = e.cross(v1);
    if (trial % 2 == 0) {
      if (attempt(world, {v1}, {v2}, {chord_middle(world, middle, v2)}, site, trial, verify,
                  options, result))
        return true;
      continue;
    }
    // The site's middle at the closed window's centre, the hand open: closing moves the fingers
    // past the material, around it.
    Attempt t;
    t.site = site;
    t.trial = trial;
    t.v1 = {v1};
    t.v2 = {v2};
    GripperPose open;
    open.palm.linear() = approach_frame(v1, v2);
    open.palm.translation() = middle - open.palm.linear() * window_centre;
    open.phi = world.model().phi_max;
    AttemptOutcome why = AttemptOutcome::kCaged;
    if (in_collision(world, open)) {
      why = AttemptOutcome::kNoFreeStart;
    } else {
      const GripperPose closed = close_until_collision(world, open, options.resolution).pose;
      t.poses.push_back(closed);
      t.penetration = penetration_depth(world, closed);
    }
    if (finish_attempt(world, t, 1, why, verify, options, result)) return true;
  }
  return false;
}

double cross_section_width(GripperWorld& world, const Vec3& a, const Vec3& b) {
  if ((b - a).norm() < 1e-12) return std::numeric_limits<double>::infinity();
  const auto [u, w] = orthogonal_basis((b - a).normalized());
  const Vec3 middle = 0.5 * (a + b);
  double widest = 0;
  for (int k = 0; k < 8; ++k) {
    const double angle = kPi * k / 8;
    const double chord = chord_length(world, middle, std::cos(angle) * u + std::sin(angle) * w);
    if (!std::isfinite(chord)) return std::numeric_limits<double>::infinity();
    widest = std::max(widest, chord);
  }
  return widest;
}

SynthesisResult region_based_synthesis(GripperWorld& world, const Polyline& p,
                                       const Polyline& p_prime, const LoopVerifier& verify,
                                       const SynthesisOptions& options) {
  return region_based_synthesis(world, cageable_edges(p, p_prime), verify, options);
}

SynthesisResult region_based_synthesis(GripperWorld& world,
                                       const std::vector<std::pair<Vec3, Vec3>>& edges,
                                       const LoopVerifier& verify,
                                       const SynthesisOptions& options) {
  if (options.hands != 1 && options.hands != 2)
    throw std::invalid_argument("synthesis: hands must be 1 or 2");
  SynthesisResult result;
  std::mt19937_64 rng(options.seed);
  for (std::size_t i = 0; i < edges.size() && !result.stopped(); ++i)
    if (cage_around_edge(world, edges[i].first, edges[i].second, i, verify, options, rng, result))
      break;
  return result;
}

SynthesisResult loop_based_synthesis(GripperWorld& world, const Polyline& approximate,
                                     const LoopVerifier& verify, const SynthesisOptions& options) {
  if (options.hands != 1 && options.hands != 2)
    throw std::invalid_argument("synthesis: hands must be 1 or 2");
  SynthesisResult result;
  const std::size_t n = approximate.size();
  if (n < 3) return result;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : approximate) centre += v;
  centre /= static_cast<double>(n);
  const Vec3 normal = mean_plane_normal(approximate, centre);
  for (std::size_t i = 0; i < n; ++i) {
    if (search_must_stop(options, result)) break;
    const auto first = loop_vertex_approach(approximate, centre, normal, i);
    if (!first) continue;
    std::vector<Vec3> v1 = {(*first)[0]}, v2 = {(*first)[1]}, targets = {(*first)[2]};
    if (options.hands == 2) {
      const auto second = loop_vertex_approach(approximate, centre, normal, (i + n / 2) % n);
      if (!second) continue;
      v1.push_back((*second)[0]);
      v2.push_back((*second)[1]);
      targets.push_back((*second)[2]);
      if (angle_between(v1[0], v1[1]) < options.min_hand_angle) {
        Attempt skipped;
        skipped.site = i;
        skipped.v1 = v1;
        skipped.v2 = v2;
        skipped.outcome = AttemptOutcome::kNotOpposed;
        if (options.clock) skipped.end_ms = options.clock();
        result.attempts.push_back(skipped);
        continue;
      }
    }
    for (std::size_t h = 0; h < targets.size(); ++h)
      targets[h] = chord_middle(world, targets[h], v2[h]);
    if (attempt(world, v1, v2, targets, i, 0, verify, options, result)) break;
  }
  return result;
}

bool grippers_overlap(const GripperModel& model, const GripperPose& a, const GripperPose& b) {
  const auto boxes_a = link_boxes(model, a), boxes_b = link_boxes(model, b);
  for (const LinkBox& p : boxes_a)
    for (const LinkBox& q : boxes_b)
      if (boxes_overlap(p.box, q.box)) return true;
  return false;
}

}  // namespace cagebench
