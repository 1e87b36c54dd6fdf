#include "cagebench/sim/refine_synthesis.hpp"

#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/no_caging_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <variant>

namespace cagebench {

double failing_margin(const Certificate& c) {
  if (c.caged()) return 0;
  double margin = 0;
  if (c.gap > 0) margin += std::max(0.0, c.gap_reach - c.epsilon);
  if (c.is_handle()) {
    if (c.handle.points == 0) return margin + 1.0;  // refused by its gap before the certificate
    if (c.handle.curves_intersect || c.handle.lk == 0) margin += 0.05;
    if (!c.handle.inside_object) margin += 0.05;
    if (c.penetrates) margin += 0.01;
    return std::max(margin, 1e-9);
  }
  if (c.paths.empty()) return margin + 1.0;  // refused by its gap before the full certificate
  const bool neck = c.feature == FeatureKind::kNeck;
  const double size = neck && c.reach_checked ? std::min(c.rho, c.diam_S) : c.diam_S;
  margin += std::max(0.0, size - c.d);
  for (const PathLinking& p : c.paths)
    if (p.curves_intersect || p.lk == 0) margin += 0.05;
  if (!c.loop_simple) margin += 0.05;
  if (!c.ends_outside_S) margin += 0.02;
  if (c.penetrates) margin += 0.01;
  return std::max(margin, 1e-9);  // refused: never 0
}

namespace {

// The loop of one or two hands at their poses; none where a hand's pads bound no window.
std::optional<Loop> loop_of(const GripperModel& model, const std::vector<GripperPose>& poses) {
  try {
    return poses.size() == 1 ? caging_loop(model, poses[0])
                             : two_hand_loop(model, poses[0], poses[1]);
  } catch (const NoCagingLoop&) {
    return std::nullopt;
  }
}

struct Refinement {
  GripperWorld& world;
  const SurfaceQueries& object;
  const CagingFeature& feature;
  std::vector<double> path_epsilons;
  const SynthesisOptions& options;
  CertifiedSynthesis& s;
  std::size_t site = 0;
  int trial = 0;

  // Records the configuration as an attempt; its margin (infinity when refused before the
  // certificate), 0 when caged (and then stored as the result).
  double evaluate(const std::vector<GripperPose>& poses) {
    const GripperModel& model = world.model();
    Attempt a;
    a.site = site;
    a.trial = trial;
    a.poses = poses;
    for (const GripperPose& p : poses) {
      a.v1.push_back(p.palm.linear().col(0));
      a.v2.push_back(p.palm.linear().col(1));
      a.penetration = std::max(a.penetration, penetration_depth(world, p));
    }
    double margin = std::numeric_limits<double>::infinity();
    if (a.penetration > options.max_penetration) {
      a.outcome = AttemptOutcome::kPenetration;
    } else if (poses.size() == 2 && grippers_overlap(model, poses[0], poses[1])) {
      a.outcome = AttemptOutcome::kHandsCollide;
    } else if (const std::optional<Loop> loop = loop_of(model, poses); !loop) {
      a.outcome = AttemptOutcome::kNoCagingLoop;
    } else {
      s.certificates.push_back(
          certify_loop(object, *loop, feature, path_epsilons, options.paper_gap));
      const Certificate& c = s.certificates.back();
      margin = failing_margin(c);
      a.outcome = c.caged() ? AttemptOutcome::kCaged : AttemptOutcome::kNotVerified;
      if (c.caged()) {
        s.result.caged = true;
        s.result.poses = poses;
        s.result.loop = *loop;
      }
    }
    if (options.clock) a.end_ms = options.clock();
    s.result.attempts.push_back(a);
    return margin;
  }

  bool stop() { return search_must_stop(options, s.result); }

  // The local search from `poses` (margin `margin`); true when it caged.
  bool descend(std::vector<GripperPose> poses, double margin, double epsilon) {
    const GripperModel& model = world.model();
    double t = 0.5 * epsilon, a = 0.1, b = 0.05;
    while (t >= options.resolution && !stop()) {
      bool improved = false;
      for (std::size_t h = 0; h < poses.size() && !improved; ++h)
        for (int move = 0; move < 14 && !improved; ++move) {
          if (stop()) return false;
          std::vector<GripperPose> next = poses;
          GripperPose& p = next[h];
          const double sign = move % 2 == 0 ? 1.0 : -1.0;
          const int axis = (move / 2) % 3;
          if (move < 6) {
            p.palm.translate(sign * t * Vec3::Unit(axis));
          } else if (move < 12) {
            p.palm.rotate(Eigen::AngleAxisd(sign * a, Vec3::Unit(axis)));
          } else {
            const double phi = std::clamp(p.phi + sign * b, model.phi_min, model.phi_max);
            if (phi == p.phi) continue;
            p.phi = phi;
          }
          const double m = evaluate(next);
          if (s.result.caged) return true;
          if (m < margin) {
            poses = next;
            margin = m;
            improved = true;
          }
        }
      if (!improved) {
        t /= 2;
        a /= 2;
        b /= 2;
      }
    }
    return false;
  }
};

}  // namespace

CertifiedSynthesis refine_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const std::vector<CagingFeature>& features,
                                              const SynthesisOptions& options, int seed_tries,
                                              int starts) {
  SynthesisOptions seeding = options;
  seeding.tries_per_edge = std::max(1, std::min(options.tries_per_edge, seed_tries));
  CertifiedSynthesis s = region_certified_synthesis(world, object, features, seeding);
  if (s.result.caged || s.result.stopped()) return s;
  // The verified attempts, least margin first.
  std::vector<std::size_t> verified;
  for (std::size_t i = 0; i < s.result.attempts.size(); ++i)
    if (s.certificate_of[i] >= 0) verified.push_back(i);
  std::vector<double> margins(s.result.attempts.size(), 0);
  for (std::size_t i : verified) margins[i] = failing_margin(s.certificates[s.certificate_of[i]]);
  std::stable_sort(verified.begin(), verified.end(),
                   [&](std::size_t x, std::size_t y) { return margins[x] < margins[y]; });
  if (verified.size() > static_cast<std::size_t>(std::max(0, starts)))
    verified.resize(static_cast<std::size_t>(std::max(0, starts)));
  const std::vector<Attempt> seeded = s.result.attempts;
  for (std::size_t i : verified) {
    const Attempt& start = seeded[i];
    const std::size_t k = start.site < s.site_feature.size() ? s.site_feature[start.site] : 0;
    const CagingFeature& feature = features[k];
    const std::vector<double> epsilons = feature_path_epsilons(object, feature);
    Refinement r{world, object, feature, epsilons, options, s, start.site, start.trial};
    const double epsilon = *std::min_element(epsilons.begin(), epsilons.end());
    // A gap-refused start has no full certificate: certify it first for its real margin.
    double margin = margins[i];
    const Certificate& first = s.certificates[s.certificate_of[i]];
    if (first.is_handle() ? first.handle.points == 0 : first.paths.empty())
      margin = r.evaluate(start.poses);
    if (s.result.caged || r.descend(start.poses, margin, epsilon)) {
      s.feature = k;
      break;
    }
    if (s.result.stopped()) break;
  }
  // Attempts and certificates were appended in step; map them again.
  s.certificate_of.clear();
  int next = 0;
  for (const Attempt& a : s.result.attempts) {
    const bool certified =
        a.outcome == AttemptOutcome::kCaged || a.outcome == AttemptOutcome::kNotVerified;
    s.certificate_of.push_back(certified ? next++ : -1);
  }
  if (s.result.caged) s.certificate = s.certificates.back();
  return s;
}

}  // namespace cagebench
