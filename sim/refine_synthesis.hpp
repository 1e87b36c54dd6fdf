#pragma once
// Certificate-driven refinement: a deterministic local search over the hand pose(s) and finger
// angle(s) of the best attempts of a short region-based search, minimising the certificate's
// failing margins. What it returns is certified by the unchanged certificate (certify_loop).

#include "cagebench/certificate/certificate.hpp"
#include "cagebench/features/candidates.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/sim/certified_synthesis.hpp"
#include "cagebench/sim/synthesis.hpp"
#include "cagebench/sim/world.hpp"

#include <vector>

namespace cagebench {

// How far a refused certificate is from caged, in metres (0 for a caged one): the sum of the
// excesses of its failed conditions with a size, gap_reach - epsilon and (neck) min(rho(l),
// diam(S(l))) - d or (fork) diam(S(l)) - d, plus fixed penalties for the conditions without one:
// 0.05 for a path not linked (or met by the loop) and for a loop that is not simple, 0.02 for an
// end point inside S(l), 0.01 for a tool curve meeting the object, 1 when only the gap was checked.
// A handle certificate: the gap excess, 0.05 for lk(l, h) = 0 (or l meeting h) and for h not
// inside, 0.01 for a tool curve meeting the object.
double failing_margin(const Certificate& c);

// Refinement: a region-based search (region_certified_synthesis) with at most `seed_tries`
// approach directions per site; when it cages nothing, its `starts` verified attempts of least
// failing_margin (earliest first among equals) are refined in turn. From each, the search tries
// in a fixed order moves of one hand's palm along its own x, y, z axes (step t), turns about them
// (step a) and finger-angle changes (step b), each way, accepting the first move that lowers the
// margin; when none does, all steps are halved, down to t below options.resolution. Steps start
// at t = epsilon / 2, a = 0.1 rad, b = 0.05 rad. A move is refused (an attempt with outcome
// kPenetration or kHandsCollide) when a hand penetrates the object by more than
// options.max_penetration or the hands overlap; otherwise its loop is certified (certify_loop,
// the full certificate) and recorded as an attempt (site and trial of its start, kNotVerified or
// kCaged). The first caged configuration ends the search; options.stop is honoured between
// moves. Deterministic for a given seed.
CertifiedSynthesis refine_certified_synthesis(GripperWorld& world, const SurfaceQueries& object,
                                              const std::vector<CagingFeature>& features,
                                              const SynthesisOptions& options, int seed_tries = 5,
                                              int starts = 3);

}  // namespace cagebench
