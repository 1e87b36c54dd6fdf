#pragma once
// Escape trials for a synthesised cage: the escape set-up (object, tet mesh, the grippers'
// boxes, the caging loop read off the grippers, the kept feature) built from a scene synthesis,
// and the opened-gripper control.

#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/escape.hpp"

#include <string>
#include <vector>

namespace cagebench {

// The world boxes of every gripper at its pose.
std::vector<OrientedBox> gripper_obstacles(const GripperModel& model,
                                           const std::vector<GripperPose>& poses);

// The poses with every finger angle set to phi_max (the opened-gripper control).
std::vector<GripperPose> opened(const GripperModel& model, std::vector<GripperPose> poses);

// The opened-gripper control of a synthesis: the first gripper opened to phi_max, every other
// gripper let go (removed). One hand: opened(). Two PR2 hands opened where they are may still
// trap an object between their interleaved fingers (a cage of its own, not certified), so the
// control breaks the two-hand loop by letting the second hand go.
std::vector<GripperPose> released(const GripperModel& model, std::vector<GripperPose> poses);

// What a deformable object keeps for `feature`: a neck's path with thickness epsilon and wide
// parts of radius d; a fork's two paths with thickness epsilon; a handle's h (closed) with
// thickness epsilon_h.
std::vector<KeptFeature> kept_features(const CagingFeature& feature);

// The configuration a synthesis' escape trials test: the certified cage, or, when none
// certified, the last attempt that reached the verifier (a complete configuration whose
// certificate refused it, so that its escape rate can be reported). Pointers into the synthesis.
struct EscapeConfiguration {
  bool certified = false;
  int attempt = -1;                          // index into result.attempts; -1 when certified
  std::vector<GripperPose> poses;            // empty when no attempt reached the verifier
  const CagingFeature* feature = nullptr;    // the feature caged (or attempted)
  const Certificate* certificate = nullptr;  // its certificate (nullptr when poses is empty)
};
EscapeConfiguration escape_configuration(const SceneSynthesis& synthesis);

// "certified cage", "uncertified" (an attempt the certificate refused) or "none" (no poses).
std::string configuration_name(const EscapeConfiguration& configuration);

// Why a synthesis left nothing to test: no feature found, or no attempt reached the verifier.
std::string nothing_to_test_reason(const SceneSynthesis& synthesis);

// The set-up for trials on escape_configuration(synthesis): the grippers' boxes (every finger
// released (the control) with `open_grippers`), the loop read off the poses as synthesised
// (caging_loop / two_hand_loop; an opened gripper is measured against the loop it was meant to
// hold), the feature kept. `tets` is the object's solid. Empty obstacles and loop when no attempt
// reached the verifier.
EscapeSetup synthesis_escape_setup(const SurfaceMesh& object, const TetMesh& tets,
                                   const GripperModel& model, const SceneSynthesis& synthesis,
                                   bool open_grippers = false);

}  // namespace cagebench
