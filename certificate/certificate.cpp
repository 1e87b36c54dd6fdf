#include "cagebench/certificate/certificate.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/loop_hull.hpp"
#include "cagebench/certificate/loop_reach.hpp"
#include "cagebench/geometry/linking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace cagebench {
namespace {

// What the loop contributes to either theorem.
struct LoopFacts {
  Polyline polygon;              // the closed curve l (tools and gaps)
  std::vector<Segment> gamma;    // the tool curves as segments (single points as zero-length)
  std::optional<LoopHull> hull;  // S(l); empty when the loop spans no plane
};

// The loop's gaps, simplicity, tools' clearance and, when `with_hull`, S(l).
LoopFacts check_loop(const SurfaceQueries& object, const Loop& loop, Certificate& c,
                     bool with_hull = true) {
  LoopFacts facts;
  facts.polygon = loop_polygon(loop);
  facts.gamma = gamma_segments(loop);
  c.gap = longest_gap(loop);
  c.gap_reach = gap_reach(loop);
  c.augmented = is_augmented(loop);
  c.loop_simple = is_simple_closed(facts.polygon);
  if (!c.loop_simple)
    c.reasons.push_back("the loop is not a simple closed curve (it meets itself)");
  if (with_hull) {
    try {
      facts.hull.emplace(loop_points(loop));
      c.hull_dimension = facts.hull->dimension();
      c.diam_S = facts.hull->diameter();
    } catch (const InputError&) {
      c.reasons.push_back("the loop's points are collinear: S(l) spans no plane");
    }
  }
  // O n Gamma = empty: no tool segment meets the surface, and no tool lies wholly inside.
  c.clearance = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < loop.tools.size(); ++t) {
    const Polyline& tool = loop.tools[t];
    if (tool.empty()) continue;
    bool meets = false;
    const double infinity = std::numeric_limits<double>::infinity();
    double clearance = infinity;
    double previous = infinity;  // the previous segment's distance (infinity: not computed)
    double lower = -infinity;    // a lower bound on the distance of the vertex tool[i]
    for (std::size_t i = 0; i == 0 || i + 1 < tool.size(); ++i) {
      const Vec3& a = tool[i];
      const Vec3& b = tool[std::min(i + 1, tool.size() - 1)];
      // The distance is 1-Lipschitz: a segment whose start is farther than its length plus the
      // clearance so far (and a margin for rounding) neither meets the surface nor lowers the
      // clearance, and needs no query (long loops skip most of theirs).
      const double length = (b - a).norm();
      if (lower - length > clearance + 1e-9 * (a.cwiseAbs().maxCoeff() + length)) {
        lower -= length;
        previous = infinity;
        continue;
      }
      // The vertex shared with the previous segment bounds this one's distance.
      const double hint = i == 0 ? previous : previous + (tool[i] - tool[i - 1]).norm();
      const double distance = object.segment_distance(a, b, hint);
      previous = distance;
      lower = distance;
      if (distance == 0 && object.segment_meets_surface(a, b)) meets = true;
      clearance = std::min(clearance, distance);
    }
    if (meets) {
      c.reasons.push_back("tool curve " + std::to_string(t) +
                          " meets the object's surface (O n Gamma is not empty)");
    } else if (object.contains(tool.front())) {
      meets = true;
      clearance = 0;
      c.reasons.push_back("tool curve " + std::to_string(t) +
                          " lies inside the object (O n Gamma is not empty)");
    }
    c.penetrates = c.penetrates || meets;
    c.clearance = std::min(c.clearance, clearance);
  }
  if (!std::isfinite(c.clearance)) c.clearance = 0;
  return facts;
}

// p_aug by `preferred` (kRadial, else the scaled hull), else by the other construction; `used`
// is set to the one that succeeded.
std::optional<Polyline> augment(const LoopHull& hull, const Vec3& u, const Vec3& v,
                                AugmentationMethod preferred, AugmentationMethod& used) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool scaled = (preferred != AugmentationMethod::kRadial) == (attempt == 0);
    std::optional<Polyline> path =
        scaled ? hull.scaled_hull_augmentation(u, v) : hull.radial_augmentation(u, v);
    if (path) {
      used = scaled ? AugmentationMethod::kScaledHull : AugmentationMethod::kRadial;
      return path;
    }
  }
  return std::nullopt;
}

// The path's name in the reasons.
std::string path_label(FeaturePath which) {
  return which == FeaturePath::kP ? "p" : "p_prime";
}

PathLinking check_path(const SurfaceQueries& object, const LoopFacts& loop, FeaturePath which,
                       const Polyline& path, const CertificateOptions& options, Certificate& c) {
  PathLinking link;
  link.path = which;
  const std::string name = path_label(which);
  link.simple = is_simple_path(path);
  if (!link.simple) c.reasons.push_back("path " + name + " is not an embedding (it meets itself)");
  bool crosses = false;
  for (std::size_t i = 0; i + 1 < path.size() && !crosses; ++i)
    crosses = object.segment_meets_surface(path[i], path[i + 1]);
  link.inside_object = !crosses && object.contains(path.front());
  if (!link.inside_object)
    c.reasons.push_back("path " + name +
                        (crosses ? " meets the object's surface" : " lies outside the object"));
  if (!loop.hull) return link;
  const LoopHull& hull = *loop.hull;
  link.u_outside_S = !hull.contains(path.front());
  link.v_outside_S = !hull.contains(path.back());
  if (!link.u_outside_S) c.reasons.push_back("the first end point of " + name + " lies in S(l)");
  if (!link.v_outside_S) c.reasons.push_back("the last end point of " + name + " lies in S(l)");
  if (!link.u_outside_S || !link.v_outside_S) return link;
  std::optional<Polyline> aug =
      augment(hull, path.front(), path.back(), options.augmentation, link.augmentation_method);
  if (!aug) {
    c.reasons.push_back("no S(l)-avoiding augmentation of " + name + " was found");
    return link;
  }
  link.augmentation = *aug;
  const LinkingResult lk = linking_number(loop.polygon, close_with_augmentation(path, *aug));
  link.curves_intersect = lk.curves_intersect;
  link.lk = lk.linking_number;
  if (lk.curves_intersect)
    c.reasons.push_back("the loop meets " + name +
                        " o -p_aug (curves intersect): no linking number");
  else if (lk.linking_number == 0)
    c.reasons.push_back("lk(l, " + name + " o -p_aug) = 0: " + name + " is not linkable to l");
  return link;
}

// A proven lower bound on the distance from the path to the surface. Ball tests try the
// feature's claim and a few fractions of it (cheap when the margin is clear); only when none is
// proven is the distance computed from the triangles near each segment.
double path_epsilon(const SurfaceQueries& object, const PathLinking& link, const Polyline& path,
                    double claimed, const CertificateOptions& options, std::size_t index) {
  if (!link.inside_object) return 0;
  if (index < options.path_epsilons.size()) return options.path_epsilons[index];
  return proven_path_epsilon(object, path, claimed);
}

// The distance from an end point inside the object to the surface, capped at the claimed d:
// the claim when a ball test proves it, otherwise the distance itself.
double end_distance(const SurfaceQueries& object, const Vec3& p, double claimed) {
  if (claimed > 0 && object.ball_is_clear(p, claimed)) return claimed;
  return object.distance(p);
}

// d and epsilon used by the conditions: the smaller of the feature's claim (when given) and
// what the mesh shows.
double used(double claimed, double measured) {
  return claimed > 0 ? std::min(claimed, measured) : measured;
}

// Corollary 1 / Proposition 2 apply in their sharp form (every gap point within
// gap_reach < epsilon of the tool curves) when the paper's epsilon' < epsilon does not hold and
// the certificate was not held to it.
bool sharp_gap_form(const Certificate& c) {
  return !c.paper_gap && !(c.gap < c.epsilon);
}

// The gap condition of Corollary 1 / Proposition 2: in its sharp form (docs/conditions.md), or
// as the paper states it when the certificate was asked to.
void check_gap(Certificate& c, const std::string& result) {
  if (c.paper_gap) {
    if (!(c.gap < c.epsilon))
      c.reasons.push_back("the gap epsilon' = " + number_text(c.gap) + " is not below epsilon = " +
                          number_text(c.epsilon) + " (" + result + " as the paper states it)");
    return;
  }
  if (!(c.gap_reach < c.epsilon))
    c.reasons.push_back("the gap epsilon' = " + number_text(c.gap) + " reaches " +
                        number_text(c.gap_reach) + " from the tool curves, not below epsilon = " +
                        number_text(c.epsilon) + " (" + result + ")");
}

// The disc condition (docs/conditions.md): each end point of the neck path blocked by its ball
// (d_e above diam(S(l)) or the bound on rho(l)) or by the largest cylinder found about it, of half
// height gap / 2 and radius above diam(S(l)) + gap / 2. Fills the certificate's disc fields and
// returns "" when every end is blocked, otherwise what fails, with the measured numbers.
std::string check_disc_condition(const SurfaceQueries& object, const Neck& neck, bool ends_inside,
                                 const CertificateOptions& options, Certificate& c) {
  c.disc_checked = true;
  c.disc_needed = c.diam_S + 0.5 * c.gap;
  DiscSearchOptions search;
  search.half_thickness = 0.5 * c.gap;
  std::string failed;
  const Vec3 ends[2] = {neck.path.front(), neck.path.back()};
  for (int e = 0; e < 2; ++e) {
    const std::string name = e == 0 ? "u" : "v";
    c.end_d[e] = ends_inside ? used(neck.d, end_distance(object, ends[e], neck.d)) : 0.0;
    c.end_discs[e].centre = ends[e];
    c.end_discs[e].half_thickness = search.half_thickness;
    if (c.end_d[e] > c.diam_S || c.end_d[e] > c.rho) {
      c.end_block[e] = EndBlock::kBall;
      continue;
    }
    if (object.contains(ends[e])) {
      const std::optional<Disc>& known = options.end_discs[e];
      c.end_discs[e] =
          known && known->centre == ends[e] && known->half_thickness == search.half_thickness
              ? *known
              : largest_disc(object, ends[e], search);
      c.end_disc_searched[e] = true;
      if (c.end_discs[e].radius > c.disc_needed) {
        c.end_block[e] = EndBlock::kDisc;
        continue;
      }
    }
    failed += std::string(failed.empty() ? "" : " and ") + "the widest flat disc found about " +
              name + ", R(" + name + ") = " + number_text(c.end_discs[e].radius);
  }
  if (!failed.empty())
    failed += " is not above diam(S(l)) + gap / 2 = " + number_text(c.disc_needed);
  return failed;
}

void finish(Certificate& c) {
  c.verdict = c.reasons.empty() ? Verdict::kCaged : Verdict::kUndecided;
}

}  // namespace

double proven_path_epsilon(const SurfaceQueries& object, const Polyline& path, double claimed) {
  if (claimed > 0 && polyline_clear_of_surface(object, path, claimed, 6)) return claimed;
  const double measured = polyline_surface_distance(object, path);
  if (claimed > 0) {
    for (double fraction : {0.98, 0.95, 0.9, 0.75, 0.5, 0.25}) {
      if (fraction * claimed <= measured) break;
      if (polyline_clear_of_surface(object, path, fraction * claimed, 6)) return fraction * claimed;
    }
  }
  return measured;
}

Polyline close_with_augmentation(const Polyline& path, const Polyline& augmentation) {
  Polyline closed = path;
  for (std::size_t i = augmentation.size() - 1; i-- > 1;) closed.push_back(augmentation[i]);
  return closed;
}

Certificate verify_neck(const SurfaceQueries& object, const Loop& loop, const Neck& neck,
                        const CertificateOptions& options) {
  if (neck.path.size() < 2) throw InputError("neck: the path needs at least two points");
  if (loop.tools.empty()) throw InputError("loop: no tool curves");
  for (const Polyline& tool : loop.tools)
    if (tool.empty()) throw InputError("loop: a tool curve has no points");
  Certificate c;
  c.feature = FeatureKind::kNeck;
  c.paper_gap = options.paper_gap;
  const LoopFacts facts = check_loop(object, loop, c);
  c.paths.push_back(check_path(object, facts, FeaturePath::kP, neck.path, options, c));
  PathLinking& p = c.paths.front();
  p.epsilon = path_epsilon(object, p, neck.path, neck.epsilon, options, 0);
  c.ends_outside_S = p.u_outside_S && p.v_outside_S;

  const Vec3& u = neck.path.front();
  const Vec3& v = neck.path.back();
  const bool ends_inside = object.contains(u) && object.contains(v);
  c.d_measured = ends_inside
                     ? std::min(end_distance(object, u, neck.d), end_distance(object, v, neck.d))
                     : 0.0;
  c.d_feature = neck.d;
  c.d = used(neck.d, c.d_measured);
  c.epsilon_feature = neck.epsilon;
  c.epsilon_measured = p.epsilon;
  c.epsilon = used(neck.epsilon, c.epsilon_measured);
  if (c.d <= 0) c.reasons.push_back("d = 0: an end of the neck path is not inside the object");
  if (c.epsilon <= 0 && p.inside_object)
    c.reasons.push_back("epsilon = 0: the neck path touches the surface");

  bool theorem_2 = false, reach = false;
  if (facts.hull) {
    theorem_2 = c.diam_S < c.d;
    const double tolerance =
        options.reach_tolerance > 0 ? options.reach_tolerance : 1e-3 * c.diam_S;
    const ReachBound bound = loop_reach_bound(loop, *facts.hull, tolerance, c.d);
    c.reach_checked = true;
    c.rho = bound.upper;
    c.rho_lower = bound.lower;
    c.rho_farthest = bound.farthest;
    reach = c.rho < c.d;
    if (!theorem_2 && !reach) {
      const std::string failed = check_disc_condition(object, neck, ends_inside, options, c);
      if (!failed.empty())
        c.reasons.push_back("diam(S(l)) = " + number_text(c.diam_S) +
                            " is not below d = " + number_text(c.d) +
                            " (Theorem 2), nor is the reach bound rho(l) <= " + number_text(c.rho) +
                            " (reach condition), nor " + failed + " (disc condition)");
    }
  }
  c.theorem.kind = TheoremKind::kTheorem2;
  const bool ends_blocked =
      c.disc_checked && c.end_block[0] != EndBlock::kNone && c.end_block[1] != EndBlock::kNone;
  c.theorem.disc =
      ends_blocked && (c.end_block[0] == EndBlock::kDisc || c.end_block[1] == EndBlock::kDisc);
  // With discs, the reach qualifier says a ball-blocked end needed rho(l).
  bool ball_needs_reach = false;
  for (int e = 0; e < 2; ++e)
    ball_needs_reach =
        ball_needs_reach || (c.end_block[e] == EndBlock::kBall && !(c.diam_S < c.end_d[e]));
  c.theorem.reach = c.theorem.disc ? ball_needs_reach : !theorem_2 && reach;
  c.theorem.corollary_1 = c.augmented;
  c.theorem.gap_reach = c.augmented && sharp_gap_form(c);
  // A gap within gap_tolerance leaves the loop closed, yet it is held to the gap condition too.
  if (c.gap > 0) check_gap(c, "Corollary 1");
  finish(c);
  return c;
}

Certificate verify_neck(const SurfaceMesh& object, const Loop& loop, const Neck& neck,
                        const CertificateOptions& options) {
  return verify_neck(SurfaceQueries(object), loop, neck, options);
}

Certificate verify_fork(const SurfaceQueries& object, const Loop& loop, const DoubleFork& fork,
                        const CertificateOptions& options) {
  if (fork.p.size() < 2 || fork.p_prime.size() < 2)
    throw InputError("double fork: p and p_prime need at least two points each");
  if (loop.tools.empty()) throw InputError("loop: no tool curves");
  for (const Polyline& tool : loop.tools)
    if (tool.empty()) throw InputError("loop: a tool curve has no points");
  Certificate c;
  c.feature = FeatureKind::kDoubleFork;
  c.paper_gap = options.paper_gap;
  const LoopFacts facts = check_loop(object, loop, c);
  c.paths.push_back(check_path(object, facts, FeaturePath::kP, fork.p, options, c));
  c.paths.push_back(check_path(object, facts, FeaturePath::kPPrime, fork.p_prime, options, c));
  c.paths[0].epsilon = path_epsilon(object, c.paths[0], fork.p, fork.epsilon, options, 0);
  c.paths[1].epsilon = path_epsilon(object, c.paths[1], fork.p_prime, fork.epsilon, options, 1);
  c.ends_outside_S = true;
  for (const PathLinking& link : c.paths)
    c.ends_outside_S = c.ends_outside_S && link.u_outside_S && link.v_outside_S;

  c.paths_meet = polylines_meet(fork.p, fork.p_prime);
  if (!c.paths_meet) c.reasons.push_back("p and p_prime do not meet (Definition 12)");
  c.d_measured = std::min({point_polyline_distance(fork.p_prime.front(), fork.p),
                           point_polyline_distance(fork.p_prime.back(), fork.p),
                           point_polyline_distance(fork.p.front(), fork.p_prime),
                           point_polyline_distance(fork.p.back(), fork.p_prime)});
  c.d_feature = fork.d;
  c.d = used(fork.d, c.d_measured);
  c.epsilon_feature = fork.epsilon;
  c.epsilon_measured = std::min(c.paths[0].epsilon, c.paths[1].epsilon);
  c.epsilon = used(fork.epsilon, c.epsilon_measured);
  if (c.d <= 0) c.reasons.push_back("d = 0: an end of one path lies on the other path");
  if (c.epsilon <= 0 && c.paths[0].inside_object && c.paths[1].inside_object)
    c.reasons.push_back("epsilon = 0: a fork path touches the surface");
  c.theorem.kind = c.augmented ? TheoremKind::kProposition2 : TheoremKind::kTheorem1;
  c.theorem.gap_reach = c.augmented && sharp_gap_form(c);
  const std::string theorem = !c.augmented          ? "Theorem 1"
                              : c.theorem.gap_reach ? "Proposition 2 (gap reach)"
                                                    : "Proposition 2";
  if (facts.hull && !(c.diam_S < c.d))
    c.reasons.push_back("diam(S(l)) = " + number_text(c.diam_S) +
                        " is not below d = " + number_text(c.d) + " (" + theorem + ")");
  // A gap within gap_tolerance leaves the loop closed, yet it is held to the gap condition too.
  if (c.gap > 0) check_gap(c, "Proposition 2");
  finish(c);
  return c;
}

Certificate verify_fork(const SurfaceMesh& object, const Loop& loop, const DoubleFork& fork,
                        const CertificateOptions& options) {
  return verify_fork(SurfaceQueries(object), loop, fork, options);
}

// --- Handles ---------------------------------------------------------------------------------

Certificate verify_handle(const SurfaceQueries& object, const Loop& loop, const Polyline& h) {
  if (loop.tools.empty()) throw InputError("loop: no tool curves");
  for (const Polyline& tool : loop.tools)
    if (tool.empty()) throw InputError("loop: a tool curve has no points");
  Polyline closed_h = h;
  if (closed_h.size() > 1 && closed_h.front() == closed_h.back()) closed_h.pop_back();
  std::size_t distinct = closed_h.empty() ? 0 : 1;
  for (std::size_t i = 1; i < closed_h.size(); ++i)
    if (closed_h[i] != closed_h[i - 1]) ++distinct;
  if (distinct < 3) throw InputError("handle: the interior loop needs at least three points");
  Certificate c;
  c.theorem.kind = TheoremKind::kHandleLinking;
  const LoopFacts facts = check_loop(object, loop, c, false);
  c.handle.points = closed_h.size();

  // Condition 2: h in int(O), every segment (the closing one too) checked exactly.
  Polyline ring = closed_h;
  ring.push_back(closed_h.front());
  bool crosses = false;
  for (std::size_t i = 0; i + 1 < ring.size() && !crosses; ++i)
    crosses = object.segment_meets_surface(ring[i], ring[i + 1]);
  c.handle.inside_object = !crosses && object.contains(ring.front());
  if (!c.handle.inside_object)
    c.reasons.push_back(crosses ? "the interior loop h meets the object's surface"
                                : "the interior loop h lies outside the object");
  c.epsilon_measured = c.handle.inside_object ? proven_path_epsilon(object, ring, 0) : 0;
  c.epsilon = c.epsilon_measured;

  // Condition 3: lk(l, h) != 0, exactly.
  const LinkingResult lk = linking_number(facts.polygon, closed_h);
  c.handle.curves_intersect = lk.curves_intersect;
  c.handle.lk = lk.linking_number;
  if (lk.curves_intersect)
    c.reasons.push_back("the loop meets the interior loop h (curves intersect): no linking number");
  else if (lk.linking_number == 0)
    c.reasons.push_back("lk(l, h) = 0: the loop does not pass through the handle");

  // Condition 4: a gap is closer than epsilon_h to the tool curves everywhere.
  if (c.gap > 0) {
    c.theorem.gap_reach = true;
    if (!(c.gap_reach < c.epsilon))
      c.reasons.push_back(
          "the gap epsilon' = " + number_text(c.gap) + " reaches " + number_text(c.gap_reach) +
          " from the tool curves, not below h's distance " +
          "to the surface epsilon_h = " + number_text(c.epsilon) + " (Handle linking)");
  }
  finish(c);
  return c;
}

Certificate verify_handle(const SurfaceMesh& object, const Loop& loop, const Polyline& h) {
  return verify_handle(SurfaceQueries(object), loop, h);
}

}  // namespace cagebench
