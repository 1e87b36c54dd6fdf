#pragma once
// A collision world holding one static object (a triangle mesh) and one gripper whose links are
// kinematic boxes, with the gripper motions of the synthesis algorithms: approach until first
// contact, close the fingers until first contact, and a collision-free start pose. Bullet does
// the contact queries; its headers stay in world.cpp. Everything here is deterministic.

#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {

// A contact between a gripper box and the object, from Bullet's contact manifolds. distance < 0
// is penetration; normal points from the object towards the gripper.
struct Contact {
  std::string link;
  std::string part;
  Vec3 on_gripper = Vec3::Zero();
  Vec3 on_object = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double distance = 0;
};

// Result of a motion: the last collision-free pose, whether a contact stopped the motion, and
// how far it went (metres of palm travel, or radians of finger angle for closing).
struct MotionResult {
  GripperPose pose;
  bool contact = false;
  double travelled = 0;
};

// The Bullet world. The object must be a closed triangle surface (so that boxes wholly inside it
// count as colliding); the gripper description is copied.
class GripperWorld {
 public:
  GripperWorld(const SurfaceMesh& object, const GripperModel& model);
  ~GripperWorld();
  GripperWorld(const GripperWorld&) = delete;
  GripperWorld& operator=(const GripperWorld&) = delete;

  const GripperModel& model() const;

  // Fixed boxes (another gripper's links, for instance) that the moving gripper must not
  // overlap: in_collision, and so every motion, counts an overlap with them as a collision.
  // Replaces the previous obstacles; an empty list removes them.
  void set_obstacles(std::vector<LinkBox> obstacles);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend std::vector<Contact> contact_points(GripperWorld&, const GripperPose&, double);
  friend bool in_collision(GripperWorld&, const GripperPose&);
  friend double penetration_depth(GripperWorld&, const GripperPose&);
  friend Vec3 chord_middle(GripperWorld&, const Vec3&, const Vec3&);
  friend double chord_length(GripperWorld&, const Vec3&, const Vec3&);
};

// Gripper-object contacts at `pose` whose distance is at most `max_distance` (0: touching or
// penetrating). Self pairs of the gripper are never reported.
std::vector<Contact> contact_points(GripperWorld& world, const GripperPose& pose,
                                    double max_distance = 0);

// True when some gripper box overlaps a triangle of the object (exact separating-axis test;
// touching does not count), lies wholly inside it, or overlaps an obstacle box (set_obstacles).
bool in_collision(GripperWorld& world, const GripperPose& pose);

// The deepest penetration of any gripper box into the object (0 when none), from the manifolds.
double penetration_depth(GripperWorld& world, const GripperPose& pose);

// Translates the palm along `direction` from `start` (which should be collision-free) until the
// first contact or `max_distance`. Coarse steps of at most half the thinnest gripper box, then
// bisection: the returned pose is collision-free and within `resolution` metres of the first
// colliding one. A start in collision returns the start with contact = true, travelled = 0.
MotionResult move_until_collision(GripperWorld& world, const GripperPose& start,
                                  const Vec3& direction, double max_distance,
                                  double resolution = 1e-4);

// Decreases the finger angle from pose.phi towards the closed angle until the first contact of
// any gripper box. Coarse steps move no box point more than half the thinnest box, then
// bisection until no box point moves more than `resolution` metres between the returned
// collision-free angle and the first colliding one. Without contact the gripper ends closed.
MotionResult close_until_collision(GripperWorld& world, const GripperPose& pose,
                                   double resolution = 1e-4);

// The middle of the object's chord through `point` along `direction`: the midpoint of the first
// surface crossings from `point` along +direction and -direction (ray tests against the mesh).
// `point` itself when it is not inside the object or a ray leaves the bounds without a crossing.
Vec3 chord_middle(GripperWorld& world, const Vec3& point, const Vec3& direction);

// The length of that chord (the two crossings' distance); infinity when `point` is not inside
// the object or a ray meets nothing.
double chord_length(GripperWorld& world, const Vec3& point, const Vec3& direction);

// The palm frame with approach axis x along v1 and closing axis y along v2 (made orthogonal to
// v1), z = x cross y: V_d collinear with V1 and V_h with V2 as in the paper.
Eigen::Matrix3d approach_frame(const Vec3& v1, const Vec3& v2);

// A collision-free open-gripper pose approaching `target` along v1: the palm oriented by
// approach_frame(v1, v2), the window's centre line through `target`, the foremost gripper point
// `standoff` metres before `target`; backed off along -v1 in steps of max(standoff, half the
// thinnest box) while in collision, up to `max_backoff` metres. Empty when no such pose is free.
std::optional<GripperPose> collision_free_eef_position(GripperWorld& world, const Vec3& v1,
                                                       const Vec3& v2, const Vec3& target,
                                                       double standoff, double max_backoff = 0.5);

}  // namespace cagebench
