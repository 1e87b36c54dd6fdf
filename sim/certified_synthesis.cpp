#include "cagebench/sim/certified_synthesis.hpp"

#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/certificate/surface_loops.hpp"
#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/necks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <variant>

namespace cagebench {

Certificate certify_loop(const SurfaceQueries& object, const Loop& loop,
                         const CagingFeature& feature, const std::vector<double>& path_epsilons,
                         bool paper_gap) {
  // rho(l) need only be told apart from d: a bound within 5 % of d decides rho(l) < d soundly
  // (the bound is an upper bound at any tolerance) and is far cheaper than the default.
  CertificateOptions options;
  options.path_epsilons = path_epsilons;
  options.paper_gap = paper_gap;
  if (const auto* handle = std::get_if<HandleFeature>(&feature))
    return verify_handle(object, loop, handle->interior.points);
  if (const Neck* neck = std::get_if<Neck>(&feature)) {
    options.reach_tolerance = 0.05 * neck->d;
    return verify_neck(object, loop, *neck, options);
  }
  return verify_fork(object, loop, std::get<DoubleFork>(feature), options);
}

std::vector<double> feature_path_epsilons(const SurfaceQueries& object,
                                          const CagingFeature& feature) {
  if (const auto* handle = std::get_if<HandleFeature>(&feature)) {
    // h's distance to the surface as verify_handle measures it (its epsilon_h).
    Polyline ring = handle->interior.points;
    if (ring.empty()) return {0.0};
    ring.push_back(ring.front());
    return {proven_path_epsilon(object, ring, 0)};
  }
  if (const Neck* neck = std::get_if<Neck>(&feature))
    return {proven_path_epsilon(object, neck->path, neck->epsilon)};
  const DoubleFork& fork = std::get<DoubleFork>(feature);
  return {proven_path_epsilon(object, fork.p, fork.epsilon),
          proven_path_epsilon(object, fork.p_prime, fork.epsilon)};
}

namespace {

// The verifier that certifies each loop and keeps every certificate, in order. A loop whose gap
// reach (gap_reach, at most epsilon' / 2) is not below the epsilon the certificate will use
// (proven_path_epsilon of the feature's paths, computed once) fails Corollary 1 / Proposition 2
// whatever else holds, so it is refused with that reason without the full certificate.
LoopVerifier recording_verifier(const SurfaceQueries& object, const CagingFeature& feature,
                                std::vector<Certificate>& certificates, bool paper_gap,
                                const std::vector<double>& path_epsilons) {
  const double epsilon = *std::min_element(path_epsilons.begin(), path_epsilons.end());
  return [&object, &feature, &certificates, epsilon, path_epsilons, paper_gap](const Loop& loop) {
    const double reach = gap_reach(loop);
    if (reach >= epsilon || (paper_gap && longest_gap(loop) >= epsilon)) {
      const bool neck = std::holds_alternative<Neck>(feature);
      const bool handle = is_handle(feature);
      const std::string result = handle ? "Handle linking" : neck ? "Corollary 1" : "Proposition 2";
      Certificate refused;
      refused.feature = feature_kind(feature);
      refused.theorem.kind = handle ? TheoremKind::kHandleLinking
                             : neck ? TheoremKind::kCorollary1
                                    : TheoremKind::kProposition2;
      refused.gap = longest_gap(loop);
      refused.gap_reach = reach;
      refused.paper_gap = paper_gap;
      refused.augmented = is_augmented(loop);
      refused.epsilon_feature = epsilon;
      refused.epsilon = epsilon;
      refused.reasons.push_back(reach < epsilon
                                    ? "gap epsilon' = " + std::to_string(refused.gap) +
                                          " is not below epsilon = " + std::to_string(epsilon) +
                                          " (" + result + " as the paper states it)"
                                    : "gap epsilon' = " + std::to_string(refused.gap) +
                                          " reaches " + std::to_string(reach) +
                                          " from the tool curves, not below epsilon = " +
                                          std::to_string(epsilon) + " (" + result + ")");
      certificates.push_back(refused);
      return false;
    }
    certificates.push_back(certify_loop(object, loop, feature, path_epsilons, paper_gap));
    return certificates.back().caged();
  };
}

// Walking the path from vertex `from` by `step` (+1 or -1), the first point farther than
// `radius` from `centre` (on the edge that leaves the ball); the path's end when none is.
Vec3 ball_exit(const Polyline& path, std::size_t from, int step, const Vec3& centre,
               double radius) {
  for (std::size_t i = from;;) {
    const std::size_t next = step > 0 ? i + 1 : i - 1;
    if ((step > 0 && next >= path.size()) || (step < 0 && i == 0)) return path[i];
    if ((path[next] - centre).norm() > radius) {
      // Solve |path[i] + t (path[next] - path[i]) - centre| = radius for t in [0, 1].
      const Vec3 d = path[next] - path[i], f = path[i] - centre;
      const double a = d.squaredNorm(), b = f.dot(d), c = f.squaredNorm() - radius * radius;
      const double t =
          a > 0 ? std::clamp((-b + std::sqrt(std::max(0.0, b * b - a * c))) / a, 0.0, 1.0) : 0.0;
      return path[i] + t * d;
    }
    i = next;
  }
}

// The path with every edge longer than `step` cut into equal pieces no longer than it.
Polyline refined_path(const Polyline& path, double step) {
  if (path.empty() || !(step > 0)) return path;
  Polyline refined{path.front()};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int pieces =
        std::max(1, static_cast<int>(std::ceil((path[i + 1] - path[i]).norm() / step)));
    for (int k = 1; k < pieces; ++k)
      refined.push_back(path[i] + (static_cast<double>(k) / pieces) * (path[i + 1] - path[i]));
    refined.push_back(path[i + 1]);
  }
  return refined;
}

// Edge (a, b) of `path` turned about its middle to the path's direction at scale `radius`: from
// where the path, walked backwards from the edge, leaves the ball of that radius about the middle
// to where it leaves it walked forwards. Skeleton paths zig-zag between tetrahedron vertices, and
// the plane orthogonal to one zig is tilted against the narrow part. Unchanged when (a, b) is not
// an edge of the path.
std::pair<Vec3, Vec3> smoothed_edge(const Polyline& path, const std::pair<Vec3, Vec3>& edge,
                                    double radius) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const bool forward = path[i] == edge.first && path[i + 1] == edge.second;
    const bool backward = path[i] == edge.second && path[i + 1] == edge.first;
    if (!forward && !backward) continue;
    const Vec3 centre = 0.5 * (edge.first + edge.second);
    const Vec3 tangent =
        ball_exit(path, i + 1, +1, centre, radius) - ball_exit(path, i, -1, centre, radius);
    if (tangent.norm() < 1e-12) return edge;
    const Vec3 half =
        (forward ? 0.5 : -0.5) * (edge.second - edge.first).norm() * tangent.normalized();
    return {centre - half, centre + half};
  }
  return edge;
}

// Half the thickness of the gripper's thinnest link along the thickness axis (z of every link
// frame, the axis the finger joints turn about): the fingertips, whose pads close on the object.
double fingertip_half_thickness(const GripperModel& model) {
  double thinnest = std::numeric_limits<double>::infinity();
  for (const GripperLink& link : model.links) {
    double half = 0;
    for (const BoxPart& box : link.boxes)
      half = std::max(half, std::abs(box.center.z()) + box.half_extents.z());
    if (!link.boxes.empty()) thinnest = std::min(thinnest, half);
  }
  return std::isfinite(thinnest) ? thinnest : 0.0;
}

LoopVerifier recording_verifier(const SurfaceQueries& object, const CagingFeature& feature,
                                std::vector<Certificate>& certificates, bool paper_gap) {
  return recording_verifier(object, feature, certificates, paper_gap,
                            feature_path_epsilons(object, feature));
}

// check_cageability for the feature with its paths' proven epsilons.
Cageability cageability_of(const GripperModel& model, const CagingFeature& feature,
                           const std::vector<double>& path_epsilons, int hands) {
  if (is_handle(feature)) {
    // One hand's planar loop linked with h holds a point of h, epsilon_h clear of the tool
    // curves, inside its window, and a gap of positive length must reach less than epsilon_h:
    // the window and gap conditions of the neck check (docs/conditions.md, "Cageability of a
    // handle"). Two hands' loops are not planar: not checked.
    const double epsilon_h = *std::min_element(path_epsilons.begin(), path_epsilons.end());
    Cageability c;
    if (hands == 1) c = check_cageability(model, epsilon_h, hands);
    c.epsilon = epsilon_h;
    c.handle = true;
    return c;
  }
  return check_cageability(model, feature_kind(feature),
                           *std::min_element(path_epsilons.begin(), path_epsilons.end()),
                           feature_d(feature), hands);
}

// h of a handle as an open path whose last point repeats its first.
Polyline closed_path(const HandleFeature& handle) {
  Polyline path = handle.interior.points;
  if (!path.empty()) path.push_back(path.front());
  return path;
}

// The edges G_c of Algorithm 5 for the feature: a neck's path edges, a fork's cageable edges, the
// edges of a handle's h (closed).
std::vector<std::pair<Vec3, Vec3>> feature_edges(const CagingFeature& f) {
  if (const auto* handle = std::get_if<HandleFeature>(&f))
    return cageable_edges(closed_path(*handle), {});
  if (const Neck* neck = std::get_if<Neck>(&f)) return cageable_edges(neck->path, {});
  const DoubleFork& fork = std::get<DoubleFork>(f);
  return cageable_edges(fork.p, fork.p_prime);
}

// The sites around which the region-based method closes the gripper: the edges G_c, a neck's
// cut into pieces no longer than epsilon / 2, each turned to its path's direction at the scale
// of the feature (smoothed_edge: d for a neck, epsilon for a fork). A handle's sites are the edges
// of h, each turned to h's direction over twice epsilon_h (about the tube's diameter): the
// gripper closes around the material with its window crossed by h, a finger through the hole.
std::vector<std::pair<Vec3, Vec3>> region_sites(const CagingFeature& f) {
  if (const auto* handle = std::get_if<HandleFeature>(&f)) {
    const Polyline path = closed_path(*handle);
    auto edges = cageable_edges(path, {});
    for (auto& e : edges) e = smoothed_edge(path, e, 2 * handle->interior.clearance);
    return edges;
  }
  if (const Neck* neck = std::get_if<Neck>(&f)) {
    const Polyline path = refined_path(neck->path, neck->epsilon / 2);
    auto edges = cageable_edges(path, {});
    for (auto& e : edges) e = smoothed_edge(path, e, neck->d);
    return edges;
  }
  const DoubleFork& fork = std::get<DoubleFork>(f);
  auto edges = feature_edges(f);
  for (auto& e : edges) {
    const auto along_p = smoothed_edge(fork.p, e, fork.epsilon);
    e = along_p != e ? along_p : smoothed_edge(fork.p_prime, e, fork.epsilon);
  }
  return edges;
}

// Maps attempts to certificates: the verifier runs exactly once for each attempt that ends
// verified or refused, in attempt order.
void index_certificates(CertifiedSynthesis& s) {
  int next = 0;
  for (const Attempt& a : s.result.attempts) {
    const bool verified =
        a.outcome == AttemptOutcome::kCaged || a.outcome == AttemptOutcome::kNotVerified;
    s.certificate_of.push_back(verified ? next++ : -1);
  }
  if (s.result.caged && !s.certificates.empty()) s.certificate = s.certificates.back();
}

}  // namespace

CertifiedSynthesis region_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const std::vector<CagingFeature>& features,
                                              const SynthesisOptions& options) {
  if (options.hands != 1 && options.hands != 2)
    throw std::invalid_argument("synthesis: hands must be 1 or 2");
  CertifiedSynthesis s;
  std::vector<LoopVerifier> verifiers;
  std::vector<std::pair<Vec3, Vec3>> edges;
  std::vector<std::size_t> edge_feature;
  for (std::size_t k = 0; k < features.size(); ++k) {
    const CagingFeature& f = features[k];
    const std::vector<double> epsilons = feature_path_epsilons(object, f);
    verifiers.push_back(recording_verifier(object, f, s.certificates, options.paper_gap, epsilons));
    s.cageability.push_back(cageability_of(world.model(), f, epsilons, options.hands));
    if (s.cageability.back().ruled_out()) continue;
    const auto own = region_sites(f);
    edges.insert(edges.end(), own.begin(), own.end());
    edge_feature.insert(edge_feature.end(), own.size(), k);
  }
  // Thinnest first. A neck site's thickness is the object's over the slab the fingertips fill
  // about the site's plane, where the pads close: the largest distance to the surface at the
  // site's middle and at half the fingertips' thickness either way along the neck. A fork or
  // handle site's is its cross-section width (a fork's central edges lie in a junction, where the
  // distance to the surface says little; along a handle it is least on the free tube, away from
  // where it joins the body). Handle sites come first, then neck sites, then fork sites; ties keep
  // their order.
  const double slab = fingertip_half_thickness(world.model());
  std::vector<std::tuple<int, double, std::size_t>> keyed;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto& [a, b] = edges[i];
    const CagingFeature& f = features[edge_feature[i]];
    const int group = is_handle(f) ? 0 : std::holds_alternative<Neck>(f) ? 1 : 2;
    double key = 0;
    if (group != 1) {
      key = cross_section_width(world, a, b);
    } else {
      const Vec3 middle = 0.5 * (a + b);
      const Vec3 along = (b - a).norm() > 0 ? Vec3((b - a).normalized()) : Vec3::Zero();
      for (double offset : {0.0, slab, -slab})
        key = std::max(key, object.distance(middle + offset * along));
    }
    keyed.emplace_back(group, key, i);
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& x, const auto& y) {
    return std::tie(std::get<0>(x), std::get<1>(x)) < std::tie(std::get<0>(y), std::get<1>(y));
  });
  std::mt19937_64 rng(options.seed);
  for (std::size_t site = 0; site < keyed.size() && !s.result.stopped(); ++site) {
    const std::size_t i = std::get<2>(keyed[site]);
    s.site_feature.push_back(edge_feature[i]);
    const auto cage = is_handle(features[edge_feature[i]]) ? cage_through_handle : cage_around_edge;
    if (cage(world, edges[i].first, edges[i].second, site, verifiers[edge_feature[i]], options, rng,
             s.result)) {
      s.feature = edge_feature[i];
      break;
    }
  }
  index_certificates(s);
  return s;
}

CertifiedSynthesis region_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const CagingFeature& feature,
                                              const SynthesisOptions& options) {
  return region_certified_synthesis(world, object, std::vector<CagingFeature>{feature}, options);
}

CertifiedSynthesis loop_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                            const CagingFeature& feature,
                                            const Polyline& approximate,
                                            const SynthesisOptions& options) {
  CertifiedSynthesis s;
  const LoopVerifier verify =
      recording_verifier(object, feature, s.certificates, options.paper_gap);
  s.result = loop_based_synthesis(world, approximate, verify, options);
  s.site_feature.assign(approximate.size(), 0);
  index_certificates(s);
  return s;
}

CertifiedSynthesis loop_certified_synthesis(GripperWorld& world, const SurfaceMesh& object_mesh,
                                            const SurfaceQueries& object,
                                            const std::vector<CagingFeature>& features,
                                            const SynthesisOptions& options) {
  CertifiedSynthesis all;
  if (features.empty()) return all;
  for (const CagingFeature& f : features)
    all.cageability.push_back(feature_cageability(world.model(), object, f, options.hands));
  const SurfaceGraph graph(object_mesh);
  for (std::size_t k = 0; k < features.size() && !all.result.stopped(); ++k) {
    if (all.cageability[k].ruled_out()) continue;
    if (search_must_stop(options, all.result)) break;
    const CagingFeature& f = features[k];
    // Algorithm 4 needs a surface caging loop around a neck or a fork; a handle is caged by the
    // region-based method only.
    if (is_handle(f)) continue;
    // The surface loop grows around the middle of the feature's narrowest cageable edge, where
    // the gripper is likeliest to close tightly (as in the region-based order).
    const auto edges = feature_edges(f);
    CagingLoopOptions loop_options;
    double narrowest = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : edges) {
      const double width = cross_section_width(world, a, b);
      if (width < narrowest) {
        narrowest = width;
        loop_options.start = 0.5 * (a + b);
      }
    }
    const FeatureLoop surface =
        std::holds_alternative<Neck>(f)
            ? neck_caging_loop(graph, object, std::get<Neck>(f), loop_options)
            : fork_caging_loop(graph, object, std::get<DoubleFork>(f), loop_options);
    if (surface.loop.tools.empty() || surface.loop.tools.front().size() < 3) continue;
    Polyline approximate = surface.loop.tools.front();
    if (approximate.size() > 1 && (approximate.front() - approximate.back()).norm() < 1e-12)
      approximate.pop_back();
    // The attempt budget is shared by the features: this one may spend what is left.
    SynthesisOptions remaining = options;
    if (options.max_attempts > 0) remaining.max_attempts -= all.result.attempts.size();
    CertifiedSynthesis one = loop_certified_synthesis(world, object, f, approximate, remaining);
    // Append this feature's attempts, sites and certificates after the earlier ones.
    const std::size_t site_offset = all.site_feature.size();
    const int certificate_offset = static_cast<int>(all.certificates.size());
    for (Attempt a : one.result.attempts) {
      a.site += site_offset;
      all.result.attempts.push_back(a);
    }
    for (int c : one.certificate_of)
      all.certificate_of.push_back(c < 0 ? -1 : c + certificate_offset);
    all.certificates.insert(all.certificates.end(), one.certificates.begin(),
                            one.certificates.end());
    all.site_feature.insert(all.site_feature.end(), one.site_feature.size(), k);
    all.result.stop = one.result.stop;
    if (one.result.caged) {
      all.result.caged = true;
      all.result.poses = one.result.poses;
      all.result.loop = one.result.loop;
      all.certificate = one.certificate;
      all.feature = k;
      break;
    }
  }
  return all;
}

Cageability feature_cageability(const GripperModel& model, const SurfaceQueries& object,
                                const CagingFeature& feature, int hands) {
  return cageability_of(model, feature, feature_path_epsilons(object, feature), hands);
}

}  // namespace cagebench
