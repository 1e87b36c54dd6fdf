#pragma once
// Cage synthesis with the real certificate around the candidate features
// (features/candidates.hpp): approach-and-close synthesis (sim/synthesis.hpp) whose verifier is
// verify_neck / verify_fork, and the certificate of every verified attempt, so that a refusal
// can say which condition failed.

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/features/candidates.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/cageability.hpp"
#include "cagebench/sim/synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <vector>

namespace cagebench {

// The certificate of `loop` for `feature`: verify_neck, verify_fork, or for a handle verify_handle
// with its interior loop h (the handle linking certificate). `path_epsilons`, when given, are the
// feature's paths' proven_path_epsilon values; `paper_gap` holds gaps to the paper's
// epsilon' < epsilon (CertificateOptions); neither applies to a handle.
Certificate certify_loop(const SurfaceQueries& object, const Loop& loop,
                         const CagingFeature& feature,
                         const std::vector<double>& path_epsilons = {}, bool paper_gap = false);

// The proven_path_epsilon of each of the feature's paths (neck: p; fork: p, p'), as the
// certificate uses them; the least is the epsilon its conditions hold gaps and clearances to. A
// handle: {epsilon_h}, h's distance to the surface as verify_handle measures it.
std::vector<double> feature_path_epsilons(const SurfaceQueries& object,
                                          const CagingFeature& feature);

// check_cageability of the world's gripper for the feature, with the least of its proven path
// epsilons. A handle is not checked (kNotChecked: the bound is proved for necks and forks).
Cageability feature_cageability(const GripperModel& model, const SurfaceQueries& object,
                                const CagingFeature& feature, int hands);

// How a certified cage is searched.
enum class SynthesisMethod {
  kRegion,  // region-based (Algorithms 5 and 6): region_certified_synthesis
  kLoop,    // loop-based (Algorithm 4) around surface caging loops: loop_certified_synthesis
  kRefine,  // a short region-based search, then a local search minimising the certificate's
            // failing margins from its best attempts (sim/refine_synthesis.hpp)
};

struct CertifiedSynthesis {
  SynthesisResult result;                 // caged only when `certificate` says caged
  std::vector<Certificate> certificates;  // certificates[k]: the k-th verified attempt's
  std::vector<int> certificate_of;        // per attempt: index into certificates, or -1
  Certificate certificate;                // of the returned loop (empty when not caged)
  std::vector<std::size_t> site_feature;  // per site (Attempt::site): index of its feature
  std::size_t feature = 0;                // the caged feature's index (when caged)
  // Per feature: the cageability check run before the search (sim/cageability.hpp); a feature
  // it rules out is not searched (no site, no attempt).
  std::vector<Cageability> cageability;
};

// Region-based synthesis (Algorithms 5 and 6) around the features' paths with each feature's
// certificate as the verifier. The sites are the edges of every neck path, cut into pieces no
// longer than epsilon / 2, and the cageable edges of every fork, each turned to its path's
// direction over the feature's size (raw skeleton paths zig-zag); they are pooled and tried
// nearest the surface first (the thinnest part, where a gripper leaves the smallest gaps; sites
// index that order), with one random stream seeded by options.seed. A handle's sites are the
// edges of its h, tried before any neck's, thinnest cross-section first. Features that
// feature_cageability rules out for options.hands give no site. Deterministic for a given seed.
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
// vertices; site_feature gives each site's feature. Features that feature_cageability rules out
// are skipped, and so are handles (no surface caging loop: the region-based method cages them).
CertifiedSynthesis loop_certified_synthesis(GripperWorld& world, const SurfaceMesh& object_mesh,
                                            const SurfaceQueries& object,
                                            const std::vector<CagingFeature>& features,
                                            const SynthesisOptions& options);

}  // namespace cagebench
