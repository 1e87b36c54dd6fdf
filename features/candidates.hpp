#pragma once
// The features a cage synthesis may cage, selected in the paper's order: the object's necks,
// else its double forks.

#include "cagebench/features/analysis.hpp"
#include "cagebench/geometry/types.hpp"

#include <string>
#include <variant>
#include <vector>

namespace cagebench {

// The feature a synthesis cages.
using CagingFeature = std::variant<Neck, DoubleFork>;

// Which kind of feature `feature` holds.
FeatureKind feature_kind(const CagingFeature& feature);

// The feature's d and epsilon (Neck::d / DoubleFork::d, and their epsilon).
double feature_d(const CagingFeature& feature);
double feature_epsilon(const CagingFeature& feature);

struct FeatureSearch {
  bool necks = true;     // look for necks first
  bool forks = true;     // then, when no neck was found, for double forks
  double min_d = -1;     // necks: NeckOptions::min_d (negative: the detector's default)
  double cell_size = 0;  // necks: NeckOptions::tet.cell_size (0: the detector's default)
  std::string cell_size_name = "the cell size";  // its name in messages (TetOptions)
  // Double forks: every fork with d above this, one per central set, widest first, at most
  // max_forks of them (negative: only the fork with the largest d).
  double fork_min_d = -1;
  std::size_t max_forks = 16;
};

// The candidate features of `object`: every neck with ball ends find_necks reports, in its
// order; when there is none, its disc-ended necks; when there is no neck (or necks are not
// searched), the double forks of analyze_double_forks (see FeatureSearch::fork_min_d). Empty when
// none exists. `object` must be a closed surface (InputError otherwise).
std::vector<CagingFeature> detect_caging_features(const SurfaceMesh& object,
                                                  const FeatureSearch& search = {});

// The candidate features of an analysis already made, as detect_caging_features selects them:
// the necks of analysis.necks with ball ends, else its disc-ended ones (when searched); without
// necks, the double forks of analysis.forks (see FeatureSearch::fork_min_d).
std::vector<CagingFeature> caging_candidates(const FeatureAnalysis& analysis,
                                             const FeatureSearch& search);

}  // namespace cagebench
