#pragma once
// Cageability before search: what one gripper hand cannot certify whatever its pose, decided from
// the hand's box geometry and the epsilon the certificate will use (docs/conditions.md, section
// "Cageability"). The check is sound: it rules a feature out only when every loop the hand can
// form around it fails a condition the certificate checks.

#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"

#include <vector>

namespace cagebench {

// Why a hand cannot cage a feature, or that it may.
enum class CageabilityVerdict {
  kPossible,        // no condition is refused at every finger angle: search
  kWindowTooSmall,  // no window holds a point epsilon clear of the tool curves (no linking)
  kGapTooWide,      // where the window could, the gap reaches epsilon or farther from the tools
  kNotChecked,      // two hands: no bound here
};

struct Cageability {
  FeatureKind feature = FeatureKind::kNeck;  // of the feature checked
  CageabilityVerdict verdict = CageabilityVerdict::kNotChecked;
  double epsilon = 0;  // the epsilon the certificate uses for the feature (proven, metres)
  // Upper bound on max over x inside the loop of dist(x, tool curves), over the finger angles
  // not refused by the gap (metres; 0 when every angle was refused by the gap).
  double window_reach = 0;
  // Lower bound on the gap's reach from the tool curves over the finger angles whose window was
  // not refused (metres; infinity when every angle's window was refused).
  double gap_reach = 0;
  double gap = 0;  // lower bound on the pad-to-pad distance at those angles (metres)
  bool ruled_out() const {
    return verdict == CageabilityVerdict::kWindowTooSmall ||
           verdict == CageabilityVerdict::kGapTooWide;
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

}  // namespace cagebench
