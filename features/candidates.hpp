#pragma once
// The features a cage synthesis may cage, selected in the paper's order: the object's necks,
// else its double forks; and, when asked for, the object's holes (handles), caged through by
// linking (docs/conditions.md, "Handles").

#include "cagebench/features/analysis.hpp"
#include "cagebench/features/handles.hpp"
#include "cagebench/geometry/types.hpp"

#include <string>
#include <variant>
#include <vector>

namespace cagebench {

// A hole of the object that a gripper loop may pass through: the interior loop h around which the
// material closes (checked inside; verify_handle's h) and the surface loop around the hole it was
// moved in from (features/handles.hpp).
struct HandleFeature {
  InteriorLoop interior;        // h: interior.points, closed; interior.clearance is epsilon_h
  SurfaceHomologyLoop surface;  // the tunnel (or mixed) loop of the basis
};

// The feature a synthesis cages.
using CagingFeature = std::variant<Neck, DoubleFork, HandleFeature>;

// True when `feature` is a hole caged by linking (a HandleFeature), not a neck or a fork.
bool is_handle(const CagingFeature& feature);

// Which kind of neck-or-fork feature `feature` holds. A handle is neither (FeatureKind names the
// paper's two kinds): check is_handle first; for a handle this returns kNeck.
FeatureKind feature_kind(const CagingFeature& feature);

// "neck", "double fork" or "handle".
std::string feature_name(const CagingFeature& feature);

// The feature's d and epsilon (Neck::d / DoubleFork::d, and their epsilon). A handle has no d
// (0); its epsilon is epsilon_h, h's distance to the surface.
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
  // Holes: one HandleFeature per interior loop of find_handles that is checked inside, before
  // the necks and forks (a cage through a hole holds whatever the object's narrow parts).
  bool handles = false;
  double min_tunnel_size = 0;  // HandleOptions::min_tunnel_size (0: its default)
};

// The handle candidates of a handle analysis: one per interior loop checked inside, in order.
std::vector<CagingFeature> handle_candidates(const HandleAnalysis& analysis);

// The candidate features of `object`: when search.handles, its handles first
// (handle_candidates of find_handles); then every neck with ball ends find_necks reports, in its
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
