#include "cagebench/features/candidates.hpp"

#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/necks.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace cagebench {

FeatureKind feature_kind(const CagingFeature& feature) {
  return std::holds_alternative<Neck>(feature) ? FeatureKind::kNeck : FeatureKind::kDoubleFork;
}

double feature_d(const CagingFeature& feature) {
  return std::visit([](const auto& f) { return f.d; }, feature);
}

double feature_epsilon(const CagingFeature& feature) {
  return std::visit([](const auto& f) { return f.epsilon; }, feature);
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
  return caging_candidates(analysis, search);
}

}  // namespace cagebench
