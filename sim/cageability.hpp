#pragma once
// Cageability before search: what one or two gripper hands cannot certify whatever their poses,
// decided from the feature's epsilon and d (any loop) and, for one hand, the hand's box geometry
// (docs/conditions.md, section "Cageability"). The check is sound: it rules a feature out only
// when every loop the hand(s) can form around it fails a condition the certificate checks.

#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"

#include <vector>

namespace cagebench {

// Why a hand cannot cage a feature, or that it may.
enum class CageabilityVerdict {
  kPossible,        // no condition is refused at every finger angle: search
  kWindowTooSmall,  // no window holds a point epsilon clear of the tool curves (no linking)
  kGapTooWide,      // where the window could, the gap reaches epsilon or farther from the tools
  kLoopTooWide,     // any loop around the path(s) reaches (neck) or spans (fork) at least d
  kNotChecked,      // not decided (a hand count other than 1 or 2, no positive epsilon)
};

struct Cageability {
  FeatureKind feature = FeatureKind::kNeck;  // of the feature checked
  // The feature is a handle's interior loop h (epsilon is its epsilon_h, `feature` unused): only
  // the window and gap conditions are checked, for one hand (docs/conditions.md).
  bool handle = false;
  CageabilityVerdict verdict = CageabilityVerdict::kNotChecked;
  double epsilon = 0;  // the epsilon the certificate uses for the feature (proven, metres)
  // Upper bound on max over x inside the loop of dist(x, tool curves), over the finger angles
  // not refused by the gap (metres; 0 when every angle was refused by the gap).
  double window_reach = 0;
  // Lower bound on the gap's reach from the tool curves over the finger angles whose window was
  // not refused (metres; infinity when every angle's window was refused).
  double gap_reach = 0;
  double gap = 0;  // lower bound on the pad-to-pad distance at those angles (metres)
  double d = 0;    // the feature's d (metres; 0 when the check was given none)
  // Lower bound, over every loop the certificate could accept for the linking and clearance, on
  // what it compares with d: rho(l) for a neck, diam(S(l)) for a double fork (metres).
  double loop_size = 0;
  bool ruled_out() const {
    return verdict == CageabilityVerdict::kWindowTooSmall ||
           verdict == CageabilityVerdict::kGapTooWide ||
           verdict == CageabilityVerdict::kLoopTooWide;
  }
};

// A sound upper bound on how fast any point of any box of the gripper moves with the finger
// angle (metres per unit of phi): for each box corner, the sum over the joints above its link of
// |multiplier| times a bound on the corner's distance from the joint's origin (the joint offsets
// below it, the farthest slide of the prismatic joints below it, and the corner's own offset) for
// a revolute joint, and |multiplier| for a prismatic one. Fixed joints add nothing.
double box_speed_bound(const GripperModel& model);

// Decides whether one hand of `model` can form a loop that the certificate could accept for a
// feature whose paths the certificate holds to `epsilon` (the least proven_path_epsilon of its
// paths). Necessary for any certificate (docs/conditions.md): a point x of the path inside the
// loop with dist(x, tool curves) >= epsilon, and a gap whose reach is below epsilon. The finger
// angles are split into intervals on which no box point moves more than a few millimetres; an
// interval is refused when a lower bound on the gap's reach is at least epsilon, or when a
// branch and bound over squares of the palm's mid-plane bounds dist(x, tool curves) below epsilon
// for every x that can lie inside the loop. `hands` other than 1: kNotChecked. Deterministic;
// milliseconds.
Cageability check_cageability(const GripperModel& model, double epsilon, int hands);

// The bound every loop obeys, whatever forms it (one hand, two hands' joins): a loop the
// certificate accepts has a point x of the path in S(l) = Conv(l) with dist(x, tool curves) >=
// epsilon, so rho(l) >= epsilon and, since S(l) is the hull of the tool curves and x lies within
// their smallest enclosing ball's radius R of them, diam(S(l)) >= sqrt(8/3) R >= sqrt(8/3)
// epsilon (Jung's theorem). A neck needs min(rho(l), diam(S(l))) < d, a double fork diam(S(l)) <
// d (the certificate's d is at most the feature's when the feature gives one): kLoopTooWide when
// d is positive and not above that bound, else kPossible. Constant time.
Cageability check_loop_size(FeatureKind feature, double epsilon, double d);

// The whole check for `hands` hands: check_loop_size, then for one hand the window and gap check
// above. Two hands are bounded by check_loop_size alone: their joins are gaps whose length and
// place the poses choose, and two opposed hands whose pad corners lie on a circle of radius
// epsilon about the path, joined across it, leave joins shorter than 2 epsilon (reach below
// epsilon) around a disc of any radius, so no bound from the hands' size is sound.
Cageability check_cageability(const GripperModel& model, FeatureKind feature, double epsilon,
                              double d, int hands);

}  // namespace cagebench
