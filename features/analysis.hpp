#pragma once
// The feature analysis of an object in the paper's order: necks first; double forks when the
// object has no neck (or when asked for both).

#include "cagebench/features/double_fork.hpp"
#include "cagebench/features/necks.hpp"

#include <optional>

namespace cagebench {

struct FeatureOptions {
  bool necks = true;          // search for necks
  bool forks = true;          // search for double forks when no neck was found
  bool forks_always = false;  // search for double forks even when necks were found
  NeckOptions neck;
  SkeletonOptions skeleton;
  // Without fork_search.min_d (< 0): the fork with the largest d, then the others with d above
  // `fork_fraction` of it (at most fork_search.max_forks), since the widest fork is not always the
  // one a loop can cage (a monitor's widest fork centres in the screen, not on the column).
  ForkSearchOptions fork_search;
  double fork_fraction = 0.5;
};

struct FeatureAnalysis {
  std::optional<NeckReport> necks;          // set when necks were searched
  std::optional<DoubleForkAnalysis> forks;  // set when double forks were searched
};

// Runs the searches FeatureOptions asks for on the closed surface `mesh` (metres), reporting
// their stages to `listener` (the fork search may be entered twice: the widest fork, then the
// others).
FeatureAnalysis detect_features(const SurfaceMesh& mesh, const FeatureOptions& options = {},
                                const StageListener& listener = {});

}  // namespace cagebench
