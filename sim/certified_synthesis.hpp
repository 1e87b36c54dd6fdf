#pragma once
// Cage synthesis with the real certificate: the object's caging features (its necks, else its
// double forks, the paper's order), approach-and-close synthesis (sim/synthesis.hpp) whose
// verifier is verify_neck / verify_fork, and the certificate of every verified attempt, so that
// a refusal can say which condition failed.

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/features/analysis.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cagebench {

// The feature a synthesis cages: a neck or a double fork.
struct CagingFeature {
  std::string kind;  // "neck" or "double fork"
  Neck neck;         // when kind == "neck"
  DoubleFork fork;   // when kind == "double fork"
};

struct FeatureSearch {
  bool necks = true;  // look for necks first
  bool forks = true;  // then, when no neck was found, for double forks
  double min_d = -1;  // necks: NeckOptions::min_d (negative: the detector's default)
  // Double forks: every fork with d above this, one per central set, widest first, at most
  // max_forks of them (negative: only the fork with the largest d).
  double fork_min_d = -1;
  std::size_t max_forks = 16;
};

// The candidate features of `object`: every neck find_necks reports, in its order; when there is
// none (or necks are not searched), the double forks of analyze_double_forks (see
// FeatureSearch::fork_min_d). Empty when neither exists. `object` must be a closed surface
// (InputError otherwise).
std::vector<CagingFeature> detect_caging_features(const SurfaceMesh& object,
                                                  const FeatureSearch& search = {});

// The candidate features of an analysis already made, as detect_caging_features selects them:
// every neck of analysis.necks (when searched); without necks, the double forks of
// analysis.forks (see FeatureSearch::fork_min_d).
std::vector<CagingFeature> caging_candidates(const FeatureAnalysis& analysis,
                                             const FeatureSearch& search);

// The first of detect_caging_features, or nullopt.
std::optional<CagingFeature> detect_caging_feature(const SurfaceMesh& object,
                                                   const FeatureSearch& search = {});

// The diameter of the gripper's caging loop when fully closed. Every loop of the gripper is at
// least this wide, so a double fork with d not above it cannot satisfy Theorem 1's
// diam(S(l)) < d: a natural FeatureSearch::fork_min_d.
double closed_loop_diameter(const GripperModel& model);

// The certificate of `loop` for `feature`: verify_neck or verify_fork. `path_epsilons`, when
// given, are the feature's paths' proven_path_epsilon values; `paper_gap` holds gaps to the
// paper's epsilon' < epsilon (CertificateOptions).
Certificate certify_loop(const SurfaceQueries& object, const Loop& loop,
                         const CagingFeature& feature,
                         const std::vector<double>& path_epsilons = {}, bool paper_gap = false);

enum class SynthesisMethod { kRegion, kLoop };

struct CertifiedSynthesis {
  SynthesisResult result;                 // caged only when `certificate` says caged
  std::vector<Certificate> certificates;  // certificates[k]: the k-th verified attempt's
  std::vector<int> certificate_of;        // per attempt: index into certificates, or -1
  Certificate certificate;                // of the returned loop (empty when not caged)
  std::vector<std::size_t> site_feature;  // per site (Attempt::site): index of its feature
  std::size_t feature = 0;                // the caged feature's index (when caged)
};

// Region-based synthesis (Algorithms 5 and 6) around the features' paths with each feature's
// certificate as the verifier. The sites are the edges of every neck path, cut into pieces no
// longer than epsilon / 2, and the cageable edges of every fork, each turned to its path's
// direction over the feature's size (raw skeleton paths zig-zag); they are pooled and tried
// nearest the surface first (the thinnest part, where a gripper leaves the smallest gaps; sites
// index that order), with one random stream seeded by options.seed. Deterministic for a given
// seed.
CertifiedSynthesis region_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const std::vector<CagingFeature>& features,
                                              const SynthesisOptions& options);

// The same for one feature.
CertifiedSynthesis region_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const CagingFeature& feature,
                                              const SynthesisOptions& options);

// Loop-based synthesis (Algorithm 4) fitted to `approximate`, a closed surface loop around the
// feature, with the certificate as the verifier.
CertifiedSynthesis loop_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                            const CagingFeature& feature,
                                            const Polyline& approximate,
                                            const SynthesisOptions& options);

// Loop-based synthesis over the features in order: for each, its surface caging loop
// (neck_caging_loop / fork_caging_loop, Algorithm 3, on `object_mesh`, grown around the middle
// of the feature's narrowest cageable edge by cross_section_width) is the approximate loop of
// Algorithm 4; the first feature that gives a certified cage ends the search. Sites are loop
// vertices; site_feature gives each site's feature.
CertifiedSynthesis loop_certified_synthesis(GripperWorld& world, const SurfaceMesh& object_mesh,
                                            const SurfaceQueries& object,
                                            const std::vector<CagingFeature>& features,
                                            const SynthesisOptions& options);

}  // namespace cagebench
