#include "cagebench/features/candidates.hpp"

#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/necks.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace cagebench {

bool is_handle(const CagingFeature& feature) {
  return std::holds_alternative<HandleFeature>(feature);
}

FeatureKind feature_kind(const CagingFeature& feature) {
  return std::holds_alternative<DoubleFork>(feature) ? FeatureKind::kDoubleFork
                                                     : FeatureKind::kNeck;
}

std::string feature_name(const CagingFeature& feature) {
  if (is_handle(feature)) return "handle";
  return std::holds_alternative<Neck>(feature) ? "neck" : "double fork";
}

double feature_d(const CagingFeature& feature) {
  if (is_handle(feature)) return 0;
  return std::holds_alternative<Neck>(feature) ? std::get<Neck>(feature).d
                                               : std::get<DoubleFork>(feature).d;
}

double feature_epsilon(const CagingFeature& feature) {
  if (const auto* handle = std::get_if<HandleFeature>(&feature)) return handle->interior.clearance;
  return std::holds_alternative<Neck>(feature) ? std::get<Neck>(feature).epsilon
                                               : std::get<DoubleFork>(feature).epsilon;
}

std::vector<CagingFeature> handle_candidates(const HandleAnalysis& analysis) {
  std::vector<CagingFeature> features;
  for (const InteriorLoop& h : analysis.interior)
    if (h.inside && h.surface_loop < analysis.loops.size())
      features.emplace_back(HandleFeature{h, analysis.loops[h.surface_loop]});
  return features;
}

std::vector<CagingFeature> caging_candidates(const FeatureAnalysis& analysis,
                                             const FeatureSearch& search) {
  std::vector<CagingFeature> features;
  if (search.necks && analysis.necks) {
    // The necks with ball ends (the paper's); the disc-ended ones only when there is none, as the
    // forks come only without necks: their sites would otherwise go first among the thinnest.
    const NeckReport& report = *analysis.necks;
    for (int disc_ended = 0; disc_ended < 2 && features.empty(); ++disc_ended)
      for (std::size_t i = 0; i < report.necks.size(); ++i) {
        const bool disc = i < report.details.size() && report.details[i].disc_ended;
        if (disc == (disc_ended == 1)) features.emplace_back(report.necks[i]);
      }
  }
  if (!features.empty() || !search.forks || !analysis.forks) return features;
  const DoubleForkAnalysis& forks = *analysis.forks;
  if (search.fork_min_d < 0) {
    for (const DoubleFork& fork : forks.forks) features.emplace_back(fork);
    return features;
  }
  // Every fork wider than fork_min_d, widest first; forks sharing their central vertices are
  // caged around the same edges, so only the widest of each central set is kept.
  ForkSearchOptions options;
  options.min_d = search.fork_min_d;
  options.max_forks = std::numeric_limits<std::size_t>::max();
  std::set<std::vector<int>> centres;
  for (const SkeletonFork& f : find_double_forks(forks.skeleton, options)) {
    std::vector<int> central = f.central;
    std::sort(central.begin(), central.end());
    if (!centres.insert(central).second) continue;
    features.emplace_back(to_double_fork(forks.skeleton, f));
    if (features.size() >= search.max_forks) break;
  }
  return features;
}

std::vector<CagingFeature> detect_caging_features(const SurfaceMesh& object,
                                                  const FeatureSearch& search) {
  std::vector<CagingFeature> handles;
  if (search.handles) {
    HandleOptions options;
    options.min_tunnel_size = search.min_tunnel_size;
    handles = handle_candidates(find_handles(object, options));
  }
  if (!search.necks && !search.forks) return handles;
  FeatureAnalysis analysis;
  if (search.necks) {
    NeckOptions options;
    options.min_d = search.min_d;
    options.tet.cell_size = search.cell_size;
    options.tet.cell_size_name = search.cell_size_name;
    analysis.necks = find_necks(object, options);
  }
  const bool found_necks = analysis.necks && !analysis.necks->necks.empty();
  if (!found_necks && search.forks) analysis.forks = analyze_double_forks(object);
  std::vector<CagingFeature> others = caging_candidates(analysis, search);
  handles.insert(handles.end(), others.begin(), others.end());
  return handles;
}

}  // namespace cagebench
