#include "cagebench/features/analysis.hpp"

#include <algorithm>
#include <exception>
#include <set>
#include <thread>

namespace cagebench {

namespace {

// The neck search and the double-fork analysis side by side: the skeleton needs the surface
// alone, so it is computed on a thread of its own while the caller's thread runs the neck search
// (tetrahedralisation, distance field, filtration). Each result is what it would be alone. When
// both fail, the neck search's error is the one rethrown, as when they run one after the other.
void necks_beside_forks(const SurfaceMesh& mesh, const FeatureOptions& options,
                        const StageListener& listener, FeatureAnalysis& analysis) {
  std::exception_ptr forks_error;
  std::thread forks([&] {
    try {
      analysis.forks = analyze_double_forks(mesh, options.skeleton, options.fork_search, listener);
    } catch (...) {
      forks_error = std::current_exception();
    }
  });
  std::exception_ptr necks_error;
  try {
    analysis.necks = find_necks(mesh, options.neck, listener);
  } catch (...) {
    necks_error = std::current_exception();
  }
  forks.join();
  if (necks_error) std::rethrow_exception(necks_error);
  if (forks_error) std::rethrow_exception(forks_error);
}

}  // namespace

FeatureAnalysis detect_features(const SurfaceMesh& mesh, const FeatureOptions& options,
                                const StageListener& listener) {
  FeatureAnalysis analysis;
  if (options.necks && options.forks && options.forks_always) {
    necks_beside_forks(mesh, options, listener, analysis);
  } else {
    if (options.necks) analysis.necks = find_necks(mesh, options.neck, listener);
    const bool no_neck = !analysis.necks || analysis.necks->necks.empty();
    if (options.forks && (no_neck || options.forks_always))
      analysis.forks = analyze_double_forks(mesh, options.skeleton, options.fork_search, listener);
  }
  if (analysis.forks) {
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
