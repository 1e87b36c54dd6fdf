#pragma once
// A planar gripper described by a JSON data file (robots/pr2_gripper.json) or by a URDF with an
// annotation file (robots/urdf_gripper.hpp; formats in robots/README.md): links made of boxes,
// revolute or prismatic finger joints driven by one closing parameter phi (the finger angle of
// the PR2), the pad-to-pad gap as a function of phi, and the caging loop read off the boxes.
// Units: metres, radians. All functions are pure and deterministic.

#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/geometry/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cagebench {

class JsonField;  // base/json_read.hpp

// One box of a link: centre and half extents along the link frame's axes.
struct BoxPart {
  std::string name;
  Vec3 center = Vec3::Zero();
  Vec3 half_extents = Vec3::Zero();
};

struct GripperLink {
  std::string name;
  std::vector<BoxPart> boxes;
};

enum class JointType { kFixed, kRevolute, kPrismatic };

// A joint between two links. A moving joint takes the value q = multiplier * phi + offset: a
// revolute joint turns its child by q about `axis` (unit, joint frame), a prismatic joint moves
// it by q along `axis`; the closing joint itself has multiplier 1.
struct GripperJoint {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent;
  std::string child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Vec3 axis = Vec3::UnitZ();
  double multiplier = 1;
  double offset = 0;
};

// How gap(phi) is computed: by the transmission formula below, or as the distance between the two
// pad corners of the box model (pad_gap; for grippers described without a transmission).
enum class GapModel { kTransmission, kPadDistance };

// gap(phi) = 2 * (t0 + r * (sin(phi + theta0) - sin(theta0))) for kTransmission.
struct GapFunction {
  GapModel model = GapModel::kTransmission;
  double r = 0;
  double theta0 = 0;
  double t0 = 0;
  double usable_max = 0;
};

// A corner of a box: (sx * hx, sy * hy, 0) in the box's own frame, sx, sy in {-1, +1}.
struct BoxCorner {
  std::string link;
  std::string box;
  double sx = 0;
  double sy = 0;
};

struct GripperModel {
  std::string name;
  std::string base_link;  // the palm; link poses are given relative to it
  std::vector<GripperLink> links;
  std::vector<GripperJoint> joints;  // ordered so that a parent comes before its children
  std::string finger_angle_joint;    // the closing joint, whose value is phi
  double phi_min = 0;                // closed
  double phi_max = 0;                // fully open
  Eigen::Isometry3d tool_frame = Eigen::Isometry3d::Identity();  // in the palm frame
  GapFunction gap;
  std::array<BoxCorner, 2> pad_corners;  // gap end points: first pad, second pad
  std::vector<std::pair<std::string, std::string>> ignored_self_pairs;
  double max_point_speed = 0;  // max |d p / d phi| over the box corners (m / rad)
  double thinnest_box = 0;     // smallest full extent of any box
};

// A gripper configuration: the palm frame in the world and the finger angle.
struct GripperPose {
  Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
  double phi = 0;
};

// A link box placed in the world: points are center + rotation * local.
struct LinkBox {
  std::string link;
  std::string part;
  OrientedBox box;
};

// The packaged PR2 gripper, read from its URDF: $CAGEBENCH_ROBOTS_DIR/pr2_gripper.urdf.json when
// that variable is set, else robots/pr2_gripper.urdf.json of the source tree, else the installed
// copy. (robots/pr2_gripper.json describes the same model with boxes only.)
std::string default_gripper_path();

// Reads and validates a gripper description: a JSON description ("cagebench-gripper-1") or a
// URDF annotation ("cagebench-gripper-urdf-1", robots/urdf_gripper.hpp), told apart by their
// "format". Throws InputError "FILE: FIELD: problem" naming the field that is missing or wrong
// (e.g. "gripper.json: joints[1].axis: expected 3 numbers").
GripperModel load_gripper(const std::string& path);

// Completes a model whose links, joints (in any order), closing range, pad corners, tool frame
// and gap function are set: orders the joints from the base outwards, checks that every joint
// moves in the palm plane and that the pad corners bound a window at 17 angles evenly along the
// closing range (both ends included), and fills max_point_speed, thinnest_box and, for
// GapModel::kPadDistance, gap.usable_max. On a mistake calls `fail(element, problem)`, which must
// throw; element is "joints", "joints.NAME", "links" or "caging_loop".
void complete_gripper_model(
    GripperModel& model,
    const std::function<void(const std::string& element, const std::string& problem)>& fail);

// Same from parsed JSON; `what` (the file name) begins error messages.
GripperModel gripper_from_json(const nlohmann::json& j, const std::string& what);

// The "gap_function" object of a description or annotation: r, theta0, t0, usable_max (a
// transmission gap). Throws InputError naming the field.
GapFunction read_gap_function(const JsonField& field);

// The pose of every link relative to the palm at finger angle phi (clamped to the range).
std::map<std::string, Eigen::Isometry3d> link_frames(const GripperModel& model, double phi);

// Every link box in world coordinates, in the order of the description.
std::vector<LinkBox> link_boxes(const GripperModel& model, const GripperPose& pose);

// The fingertip gap at phi: the transmission model's, or pad_gap for GapModel::kPadDistance.
double gap(const GripperModel& model, double phi);

// The phi giving `gap_value` (inverse of gap(), which must grow with phi), clamped to
// [phi_min, phi_max].
double phi_for_gap(const GripperModel& model, double gap_value);

// The distance between the two pad corners of the box model at phi (the caging loop's gap).
double pad_gap(const GripperModel& model, double phi);

// The tool frame in the world.
Eigen::Isometry3d tool_pose(const GripperModel& model, const GripperPose& pose);

// A point inside the gripper's window (the free region enclosed by palm, fingers and pads) in
// the world: halfway between the gap's midpoint and the palm surface behind it.
Vec3 window_point(const GripperModel& model, const GripperPose& pose);

// True when boxes of two different links overlap, except the ignored self-collision pairs.
bool self_collision(const GripperModel& model, const GripperPose& pose);

// The caging loop of one gripper: one tool curve in the palm's mid-plane along the boundary of
// the window, from the first pad corner along that finger's inner edges, the palm's front face
// and the other finger to the second pad corner; the gap (back() -> front()) is the pad-to-pad
// segment. Throws NoCagingLoop (robots/no_caging_loop.hpp) when the description's pad corners do
// not bound the window at pose.phi.
Loop caging_loop(const GripperModel& model, const GripperPose& pose);

// {"position": [x, y, z], "rotation": [3 rows], "quaternion": [w, x, y, z], "phi", "gap"}: the
// palm frame in the world, the finger angle and its transmission gap.
nlohmann::json pose_to_json(const GripperModel& model, const GripperPose& pose);

// Reads "position", "rotation" (3 rows, orthonormal within 1e-6) or else "quaternion" (w, x, y,
// z; normalised), and "phi". Throws InputError "FILE: FIELD: problem" (base/json_read.hpp).
GripperPose read_gripper_pose(const JsonField& field);

// read_gripper_pose of the document `j`; `what` (a file name) begins error messages.
GripperPose pose_from_json(const nlohmann::json& j, const std::string& what);

// One augmented loop through two grippers: tool A, gap to tool B, tool B, gap back to A. Each
// hand's curve is its caging_loop curve extended along the pads' inner faces to their front
// corners and split at its arc-length middle into two arms; each arm of A is joined to an arm of
// B at their closest points (the pairing whose longer gap is shorter), and each curve is trimmed
// to the part between its two joins, which holds its middle (the palm).
Loop two_hand_loop(const GripperModel& model, const GripperPose& a, const GripperPose& b);

// The diameter of the gripper's caging loop when fully closed (phi_min). Every loop of the
// gripper is at least this wide, so a double fork with d not above it cannot satisfy Theorem 1's
// diam(S(l)) < d: a natural FeatureSearch::fork_min_d.
double closed_loop_diameter(const GripperModel& model);

}  // namespace cagebench
