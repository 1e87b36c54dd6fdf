#pragma once
// Grippers described by a URDF and an annotation file (format "cagebench-gripper-urdf-1",
// robots/README.md). The URDF gives links, collision geometry (box, cylinder, sphere or mesh) and
// joints (revolute, prismatic, fixed, with limits and mimic couplings); the annotation names the
// URDF, the palm link, the finger chains, the closing joint and its range, the coupling of every
// other finger joint to it, the tool frame, the pad corners whose gap is the caging loop's gap
// and, optionally, the transmission gap function. The result is an ordinary GripperModel.

#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace cagebench {

// True when the document's "format" is "cagebench-gripper-urdf-1".
bool is_urdf_annotation(const nlohmann::json& document);

// The gripper of the annotation `document` read from the file `path` (relative file names in it
// are taken from the annotation's folder). Collision geometry becomes boxes in the link frames:
// a box as it is; a cylinder, a sphere or a mesh (read with mesh/io) as its bounding box in its
// collision frame. A collision origin may turn a shape only by multiples of 90 degrees about the
// link's axes. Links and joints are ordered breadth first from the palm, by depth along the
// finger chains, then in the annotation's finger order. Throws InputError with one line naming
// the file and the element: "hand.urdf: child link [tip] of joint [tip_joint] not found",
// "hand.json: fingers[1].joints[0]: joint j starts at link a, not at the palm link palm".
GripperModel gripper_from_annotation(const nlohmann::json& document, const std::string& path);

// One piece of a gripper's visual geometry: a triangle mesh in the frame of its link.
struct LinkMesh {
  std::string link;
  SurfaceMesh mesh;
};

// The visual geometry of the gripper description at `path`: for a URDF annotation every
// <visual> of the gripper's links as a triangle mesh in its link's frame (a mesh file read with
// mesh/io and scaled, a box, a cylinder of 32 sides, a sphere of 16 x 32 quads), its origin
// applied; for a JSON description nothing (it has no visual geometry). The links are those of
// load_gripper(path). Throws InputError as load_gripper, or naming the visual that is wrong.
std::vector<LinkMesh> load_gripper_visuals(const std::string& path);

}  // namespace cagebench
