#pragma once
// Escape trials for a synthesised cage: the escape set-up (object, tet mesh, the grippers'
// boxes, the caging loop read off the grippers, the kept feature) built from a scene synthesis,
// and the opened-gripper control.

#include "caging/types.hpp"
#include "robots/gripper.hpp"
#include "sim/escape.hpp"
#include "sim/scene_synthesis.hpp"

#include <vector>

namespace cage {

// The world boxes of every gripper at its pose.
std::vector<ObstacleBox> gripper_obstacles(const GripperModel& model,
                                           const std::vector<GripperPose>& poses);

// The poses with every finger angle set to phi_max (the opened-gripper control).
std::vector<GripperPose> opened(const GripperModel& model, std::vector<GripperPose> poses);

// What a deformable object keeps for `feature`: a neck's path with thickness epsilon and wide
// parts of radius d; a fork's two paths with thickness epsilon.
std::vector<KeptFeature> kept_features(const CagingFeature& feature);

// The set-up for trials on the synthesis' configuration: the poses of the certified cage (or,
// when none certified, of the last attempt that reached the verifier, so that its escape rate
// can be reported), the loop read off them (caging_loop / two_hand_loop), the feature kept.
// `tets` is the object's solid. Empty obstacles when no attempt reached the verifier.
EscapeSetup synthesis_escape_setup(const SurfaceMesh& object, const TetData& tets,
                                   const GripperModel& model, const SceneSynthesis& synthesis,
                                   bool open_grippers = false);

}  // namespace cage
