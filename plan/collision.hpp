#pragma once
// Collision and clearance between a rigidly moving body and fixed tools, for the escape planner:
// the body's triangle surface (or its kept rigid core of capsules and balls) against the tools'
// boxes and wires, through FCL's bounding-volume hierarchies. Every query is const and may run
// from several threads at once.

#include "cagebench/certificate/kept_feature.hpp"
#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/geometry/types.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {

// A segment swept by a ball: a piece of a wire tool or of a kept core.
struct Capsule {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double radius = 0;
};

// A ball; also a bounding sphere.
struct Ball {
  Vec3 center = Vec3::Zero();
  double radius = 0;
};

// The moving body at its start placement (world coordinates, metres): a closed triangle surface,
// or, when `surface` has no faces, the union of `capsules` and `balls` (a kept rigid core).
struct PlanBody {
  SurfaceMesh surface;
  std::vector<Capsule> capsules;
  std::vector<Ball> balls;
};

// The fixed tools: solid boxes (gripper links, caging boxes) and wires (capsules along the tool
// curves of a loop). The wire is checked as one tool: each segment an octagonal prism around its
// cylinder (circumscribed, up to 8% wider than the capsule; the round ends left to the
// neighbouring segments), so that one query covers the whole wire.
struct PlanTools {
  std::vector<OrientedBox> boxes;
  std::vector<Capsule> wires;
};

// A motion of the body: world point = motion * (point at the start placement).
using Motion = Eigen::Isometry3d;

class CollisionWorld {
 public:
  // Builds the body's hierarchy. Throws InputError for an empty body, no tools, a face index out
  // of range, or a non-finite or non-positive size.
  CollisionWorld(const PlanBody& body, const PlanTools& tools);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  // The body's bounding sphere at its start placement, and the tools' bounding sphere.
  Ball body_sphere() const;
  Ball tools_sphere() const;
  // The smallest full extent of a box or diameter of a wire.
  double thinnest_tool() const;
  std::size_t tool_count() const;
  // "box 3 (centre [x, y, z] m)" or "the wire (96 pieces from ...)": a tool named for messages;
  // index as below.
  std::string tool_name(int index) const;

  // The index of a tool (boxes first, then the wire) that the body moved by `motion` overlaps, or
  // -1. Touching counts as overlap. A surface body detects the crossing of surfaces only: a tool
  // wholly inside it, or it wholly inside a tool, is found by start_problem, and no motion step
  // of the planner is long enough to reach such a placement from a free one.
  int colliding_tool(const Motion& motion) const;
  bool collides(const Motion& motion) const { return colliding_tool(motion) >= 0; }

  // The smallest distance between the body moved by `motion` and the tools; 0 when they overlap.
  double clearance(const Motion& motion) const;

  // Why the body cannot start at its start placement (it overlaps a tool, a tool lies inside it,
  // or it lies inside a tool), or nothing when it can.
  std::optional<std::string> start_problem() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The kept rigid core of a partially deformable object as a body: per feature one capsule of
// radius `thickness` per path segment (a ball for a one-point path), and a ball of radius
// `end_radius` at each end of the path when it is positive (a neck's wide parts).
PlanBody core_body(const std::vector<KeptFeature>& features);

}  // namespace cagebench
