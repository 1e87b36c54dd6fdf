#include "sim/certified_synthesis.hpp"

#include "caging/caging_loops.hpp"
#include "caging/double_fork.hpp"
#include "caging/loop.hpp"
#include "caging/necks.hpp"
#include "caging/surface_loops.hpp"

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace cage {

std::vector<CagingFeature> detect_caging_features(const SurfaceMesh& object,
                                                  const FeatureSearch& search) {
  std::vector<CagingFeature> features;
  if (search.necks) {
    NeckOptions options;
    options.min_d = search.min_d;
    for (const Neck& neck : find_necks(object, options).necks)
      features.push_back(CagingFeature{"neck", neck, {}});
  }
  if (features.empty() && search.forks) {
    const DoubleForkAnalysis analysis = analyze_double_forks(object);
    if (search.fork_min_d < 0 || analysis.forks.empty()) {
      for (const DoubleFork& fork : analysis.forks)
        features.push_back(CagingFeature{"double fork", {}, fork});
      return features;
    }
    // Every fork wider than fork_min_d, widest first; forks sharing their central vertices are
    // caged around the same edges, so only the widest of each central set is kept.
    ForkSearchOptions options;
    options.min_d = search.fork_min_d;
    options.max_forks = std::numeric_limits<std::size_t>::max();
    std::set<std::vector<int>> centres;
    for (const SkeletonFork& f : find_double_forks(analysis.skeleton, options)) {
      std::vector<int> central = f.central;
      std::sort(central.begin(), central.end());
      if (!centres.insert(central).second) continue;
      features.push_back(CagingFeature{"double fork", {}, to_double_fork(analysis.skeleton, f)});
      if (features.size() >= search.max_forks) break;
    }
  }
  return features;
}

std::optional<CagingFeature> detect_caging_feature(const SurfaceMesh& object,
                                                   const FeatureSearch& search) {
  auto features = detect_caging_features(object, search);
  if (features.empty()) return std::nullopt;
  return features.front();
}

double closed_loop_diameter(const GripperModel& model) {
  GripperPose closed;
  closed.phi = model.phi_min;
  double diameter = 0;
  const Polyline curve = caging_loop(model, closed).tools.front();
  for (const Vec3& a : curve)
    for (const Vec3& b : curve) diameter = std::max(diameter, (a - b).norm());
  return diameter;
}

Certificate certify_loop(const SurfaceQueries& object, const Loop& loop,
                         const CagingFeature& feature, const std::vector<double>& path_epsilons) {
  // rho(l) need only be told apart from d: a bound within 5 % of d decides rho(l) < d soundly
  // (the bound is an upper bound at any tolerance) and is far cheaper than the default.
  CertificateOptions options;
  options.path_epsilons = path_epsilons;
  if (feature.kind == "neck") {
    options.reach_tolerance = 0.05 * feature.neck.d;
    return verify_neck(object, loop, feature.neck, options);
  }
  return verify_fork(object, loop, feature.fork, options);
}

namespace {

// The verifier that certifies each loop and keeps every certificate, in order. A loop whose gap
// epsilon' is not below the epsilon the certificate will use (proven_path_epsilon of the
// feature's paths, computed once) fails Corollary 1 / Proposition 2 whatever else holds, so it
// is refused with that reason without the full certificate.
LoopVerifier recording_verifier(const SurfaceQueries& object, const CagingFeature& feature,
                                std::vector<Certificate>& certificates) {
  std::vector<double> path_epsilons;
  if (feature.kind == "neck") {
    path_epsilons.push_back(proven_path_epsilon(object, feature.neck.path, feature.neck.epsilon));
  } else {
    path_epsilons.push_back(proven_path_epsilon(object, feature.fork.p, feature.fork.epsilon));
    path_epsilons.push_back(
        proven_path_epsilon(object, feature.fork.p_prime, feature.fork.epsilon));
  }
  const double epsilon = *std::min_element(path_epsilons.begin(), path_epsilons.end());
  return [&object, &feature, &certificates, epsilon, path_epsilons](const Loop& loop) {
    const double gap = longest_gap(loop);
    if (gap >= epsilon) {
      Certificate refused;
      refused.feature = feature.kind;
      refused.theorem = feature.kind == "neck" ? "Corollary 1" : "Proposition 2";
      refused.gap = gap;
      refused.augmented = true;
      refused.epsilon_feature = epsilon;
      refused.reasons.push_back("gap epsilon' = " + std::to_string(gap) +
                                " is not below epsilon = " + std::to_string(epsilon) + " (" +
                                refused.theorem + ")");
      certificates.push_back(refused);
      return false;
    }
    certificates.push_back(certify_loop(object, loop, feature, path_epsilons));
    return certificates.back().caged();
  };
}

// The edges G_c of Algorithm 5 for the feature: a neck's path edges, a fork's cageable edges.
std::vector<std::pair<Vec3, Vec3>> feature_edges(const CagingFeature& f) {
  return f.kind == "neck" ? cageable_edges(f.neck.path, {})
                          : cageable_edges(f.fork.p, f.fork.p_prime);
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
    verifiers.push_back(recording_verifier(object, f, s.certificates));
    const auto own = feature_edges(f);
    edges.insert(edges.end(), own.begin(), own.end());
    edge_feature.insert(edge_feature.end(), own.size(), k);
  }
  // Narrowest cross-section first; ties keep their order.
  std::vector<std::pair<double, std::size_t>> keyed;
  for (std::size_t i = 0; i < edges.size(); ++i)
    keyed.emplace_back(cross_section_width(world, edges[i].first, edges[i].second), i);
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::mt19937_64 rng(options.seed);
  for (std::size_t site = 0; site < keyed.size(); ++site) {
    const std::size_t i = keyed[site].second;
    s.site_feature.push_back(edge_feature[i]);
    if (cage_around_edge(world, edges[i].first, edges[i].second, site, verifiers[edge_feature[i]],
                         options, rng, s.result)) {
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
  const LoopVerifier verify = recording_verifier(object, feature, s.certificates);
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
  const SurfaceGraph graph(object_mesh);
  for (std::size_t k = 0; k < features.size(); ++k) {
    const CagingFeature& f = features[k];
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
    const FeatureLoop surface = f.kind == "neck"
                                    ? neck_caging_loop(graph, object, f.neck, loop_options)
                                    : fork_caging_loop(graph, object, f.fork, loop_options);
    if (surface.loop.tools.empty() || surface.loop.tools.front().size() < 3) continue;
    Polyline approximate = surface.loop.tools.front();
    if (approximate.size() > 1 && (approximate.front() - approximate.back()).norm() < 1e-12)
      approximate.pop_back();
    CertifiedSynthesis one = loop_certified_synthesis(world, object, f, approximate, options);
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

}  // namespace cage
