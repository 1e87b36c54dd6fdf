#include "cagebench/features/analysis.hpp"

#include <algorithm>
#include <set>

namespace cagebench {

FeatureAnalysis detect_features(const SurfaceMesh& mesh, const FeatureOptions& options,
                                const StageListener& listener) {
  FeatureAnalysis analysis;
  if (options.necks) analysis.necks = find_necks(mesh, options.neck, listener);
  const bool no_neck = !analysis.necks || analysis.necks->necks.empty();
  if (options.forks && (no_neck || options.forks_always)) {
    analysis.forks = analyze_double_forks(mesh, options.skeleton, options.fork_search, listener);
    DoubleForkAnalysis& a = *analysis.forks;
    if (options.fork_search.min_d < 0 && !a.forks.empty() && options.fork_fraction < 1) {
      ForkSearchOptions wider = options.fork_search;
      wider.min_d = options.fork_fraction * a.forks.front().d;
      wider.max_forks = 100 * std::max<std::size_t>(1, options.fork_search.max_forks);
      const StageScope stage(listener, Stage::kForkSearch);
      const std::vector<SkeletonFork> all = find_double_forks(a.skeleton, wider, &a.search_stats);
      // Forks sharing their central vertices cage alike: keep the widest of each.
      std::set<std::vector<int>> centres;
      a.skeleton_forks.clear();
      for (const SkeletonFork& f : all) {
        std::vector<int> central(f.central.begin(), f.central.end());
        std::sort(central.begin(), central.end());
        if (!centres.insert(central).second) continue;
        a.skeleton_forks.push_back(f);
        if (a.skeleton_forks.size() >= options.fork_search.max_forks) break;
      }
      a.forks.clear();
      for (const SkeletonFork& f : a.skeleton_forks)
        a.forks.push_back(to_double_fork(a.skeleton, f));
    }
  }
  return analysis;
}

}  // namespace cagebench
