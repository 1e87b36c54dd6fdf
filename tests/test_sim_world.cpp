// The Bullet gripper world: approach and closing motions stop at the analytic first contact,
// penetration depths are measured, and the motions are deterministic.

#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>

namespace {

using cagebench::GripperModel;
using cagebench::GripperPose;
using cagebench::SurfaceMesh;
using cagebench::Vec3;

const GripperModel& pr2() {
  static const GripperModel model = cagebench::load_gripper(
      std::filesystem::path(CAGEBENCH_SOURCE_DIR) / "robots/pr2_gripper.json");
  return model;
}

// An axis-aligned box [lo, hi], outward-oriented.
SurfaceMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  SurfaceMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A closed prism around the z axis through `centre`: n vertices on the circle of radius r
// (vertex k at angle 2 pi k / n, so with n divisible by 4 the prism reaches exactly +-r in x, y).
SurfaceMesh cylinder_mesh(const Vec3& centre, double r, double half_height, int n) {
  SurfaceMesh m;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    m.vertices.push_back(centre + Vec3(r * std::cos(a), r * std::sin(a), -half_height));
    m.vertices.push_back(centre + Vec3(r * std::cos(a), r * std::sin(a), half_height));
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.push_back(centre - Vec3(0, 0, half_height));
  m.vertices.push_back(centre + Vec3(0, 0, half_height));
  for (int k = 0; k < n; ++k) {
    const int a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % n), b1 = b0 + 1;
    m.faces.push_back({a0, b0, b1});
    m.faces.push_back({a0, b1, a1});
    m.faces.push_back({bottom, b0, a0});
    m.faces.push_back({bottom + 1, a1, b1});
  }
  return m;
}

// The largest coordinate of any gripper box corner along n.
double support(const GripperPose& pose, const Vec3& n) {
  double best = -1e9;
  for (const cagebench::LinkBox& b : cagebench::link_boxes(pr2(), pose))
    for (int c = 0; c < 8; ++c) {
      const Vec3 s(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      best =
          std::max(best, n.dot(b.box.center + b.box.rotation * s.cwiseProduct(b.box.half_extents)));
    }
  return best;
}

GripperPose tilted_open_pose() {
  GripperPose pose;
  pose.palm = Eigen::Translation3d(0.02, -0.03, 0.01) *
              Eigen::AngleAxisd(0.4, Vec3(0.3, -1, 0.2).normalized());
  pose.phi = 0.4;
  return pose;
}

TEST(SimWorld, ApproachStopsAtTheAnalyticContactWithAWall) {
  // A wall x in [0.5, 0.6], wide in y and z; the palm approaches along +x, tilted.
  cagebench::GripperWorld world(box_mesh(Vec3(0.5, -0.4, -0.4), Vec3(0.6, 0.4, 0.4)), pr2());
  const GripperPose start = tilted_open_pose();
  const double contact = 0.5 - support(start, Vec3::UnitX());
  for (double resolution : {1e-3, 1e-4}) {
    const cagebench::MotionResult r =
        cagebench::move_until_collision(world, start, Vec3::UnitX(), 1.0, resolution);
    ASSERT_TRUE(r.contact);
    EXPECT_LE(r.travelled, contact + 1e-5);
    EXPECT_GE(r.travelled, contact - resolution - 1e-5);
    EXPECT_FALSE(cagebench::in_collision(world, r.pose));
    EXPECT_LE(cagebench::penetration_depth(world, r.pose), 1e-5);
    EXPECT_LT(
        (r.pose.palm.translation() - start.palm.translation() - r.travelled * Vec3::UnitX()).norm(),
        1e-12);
  }
  // Too short a motion ends without contact.
  const cagebench::MotionResult short_move =
      cagebench::move_until_collision(world, start, Vec3::UnitX(), 0.5 * contact, 1e-4);
  EXPECT_FALSE(short_move.contact);
  EXPECT_DOUBLE_EQ(short_move.travelled, 0.5 * contact);
}

TEST(SimWorld, PenetrationDepthMatchesTheOverlap) {
  cagebench::GripperWorld world(box_mesh(Vec3(0.5, -0.4, -0.4), Vec3(0.6, 0.4, 0.4)), pr2());
  GripperPose pose;
  pose.phi = 0.3;
  const double front = support(pose, Vec3::UnitX());
  for (double depth : {0.0005, 0.002, 0.004}) {
    pose.palm.translation() = Vec3(0.5 - front + depth, 0, 0);
    EXPECT_TRUE(cagebench::in_collision(world, pose));
    EXPECT_NEAR(cagebench::penetration_depth(world, pose), depth, 5e-5) << depth;
    const auto contacts = cagebench::contact_points(world, pose);
    ASSERT_FALSE(contacts.empty());
    for (const cagebench::Contact& c : contacts) {
      EXPECT_EQ(c.part, "pad");             // the pads are the foremost boxes
      EXPECT_NEAR(c.normal.x(), -1, 1e-3);  // the wall pushes the gripper back
    }
  }
  pose.palm.translation() = Vec3(0.5 - front - 0.001, 0, 0);
  EXPECT_FALSE(cagebench::in_collision(world, pose));
  EXPECT_EQ(cagebench::penetration_depth(world, pose), 0.0);
  EXPECT_TRUE(cagebench::contact_points(world, pose, 0).empty());
  EXPECT_FALSE(cagebench::contact_points(world, pose, 0.002).empty());  // near, within 2 mm
}

TEST(SimWorld, BoxesWhollyInsideTheObjectCollide) {
  cagebench::GripperWorld world(box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1)), pr2());
  GripperPose pose;
  pose.phi = 0.2;
  EXPECT_TRUE(cagebench::in_collision(world, pose));
  EXPECT_GT(cagebench::penetration_depth(world, pose), 0.005);
  // An object wholly inside the palm core collides too.
  cagebench::GripperWorld tiny(box_mesh(Vec3(0.07, -0.001, -0.001), Vec3(0.072, 0.001, 0.001)),
                               pr2());
  EXPECT_TRUE(cagebench::in_collision(tiny, pose));
}

// The pads' inner faces are at y = +-(tip_y(phi) - 0.01495); they touch a cylinder of radius r
// standing between them when tip_y(phi) - 0.01495 = r.
double analytic_contact_phi(double r) {
  const double arm = std::hypot(0.09137, 0.00495), lead = std::atan2(0.00495, 0.09137);
  return std::asin((r + 0.01495 - 0.01) / arm) - lead;
}

TEST(SimWorld, ClosingStopsWhenThePadsTouchACylinder) {
  const double r = 0.02, resolution = 1e-4;
  const double phi_c = analytic_contact_phi(r);
  cagebench::GripperWorld world(cylinder_mesh(Vec3(0.178, 0, 0), r, 0.1, 64), pr2());
  GripperPose open;
  open.phi = pr2().phi_max;
  ASSERT_FALSE(cagebench::in_collision(world, open));
  const cagebench::MotionResult closed = cagebench::close_until_collision(world, open, resolution);
  ASSERT_TRUE(closed.contact);
  EXPECT_GE(closed.pose.phi, phi_c - 1e-5);
  EXPECT_LE(closed.pose.phi, phi_c + resolution / pr2().max_point_speed + 1e-5);
  EXPECT_NEAR(closed.travelled, pr2().phi_max - closed.pose.phi, 1e-15);
  EXPECT_GE(cagebench::pad_gap(pr2(), closed.pose.phi), 2 * r - 2e-5);
  EXPECT_LE(cagebench::pad_gap(pr2(), closed.pose.phi), 2 * r + 2 * resolution + 2e-5);
  EXPECT_LE(cagebench::penetration_depth(world, closed.pose), 1e-3);
  EXPECT_FALSE(cagebench::in_collision(world, closed.pose));
  const auto near = cagebench::contact_points(world, closed.pose, 2 * resolution);
  ASSERT_FALSE(near.empty());
  for (const cagebench::Contact& c : near) {
    EXPECT_EQ(c.part, "pad");
    EXPECT_NEAR(std::abs(c.on_object.y()), r, 2 * resolution + 1e-5);
  }
  // Without an object the fingers close fully.
  cagebench::GripperWorld far_away(cylinder_mesh(Vec3(5, 5, 5), r, 0.1, 16), pr2());
  const cagebench::MotionResult empty =
      cagebench::close_until_collision(far_away, open, resolution);
  EXPECT_FALSE(empty.contact);
  EXPECT_EQ(empty.pose.phi, pr2().phi_min);
}

TEST(SimWorld, ApproachAndCloseCageACylinderInTheWindow) {
  // A neck-like cylinder along z; the gripper approaches along V1 = +x with fingers along V2.
  const double r = 0.02;
  const Vec3 centre(0.4, 0.1, -0.05);
  cagebench::GripperWorld world(cylinder_mesh(centre, r, 0.1, 64), pr2());
  const auto start =
      cagebench::collision_free_eef_position(world, Vec3(2, 0, 0), Vec3(0.3, 1, 0), centre, 0.01);
  ASSERT_TRUE(start.has_value());
  EXPECT_FALSE(cagebench::in_collision(world, *start));
  EXPECT_LT((start->palm.linear().col(0) - Vec3::UnitX()).norm(), 1e-12);
  EXPECT_LT((start->palm.linear().col(1) - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_NEAR((start->palm.inverse() * centre).y(), 0, 1e-12);  // window centre line
  EXPECT_NEAR((start->palm.inverse() * centre).z(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(start->phi, pr2().phi_max);

  const double resolution = 1e-4;
  const cagebench::MotionResult moved =
      cagebench::move_until_collision(world, *start, Vec3::UnitX(), 0.5, resolution);
  ASSERT_TRUE(moved.contact);
  // The cylinder passes between the open pads and meets the palm's front face (x = 0.125).
  const double palm_face_x = moved.pose.palm.translation().x() + 0.125;
  EXPECT_LE(palm_face_x, centre.x() - r + 1e-5);
  EXPECT_GE(palm_face_x, centre.x() - r - resolution - 1e-5);

  const cagebench::MotionResult closed =
      cagebench::close_until_collision(world, moved.pose, resolution);
  ASSERT_TRUE(closed.contact);
  EXPECT_LE(cagebench::penetration_depth(world, closed.pose), 1e-3);
  const cagebench::Loop loop = cagebench::caging_loop(pr2(), closed.pose);
  const cagebench::Polyline& tool = loop.tools.front();
  EXPECT_LT((tool.front() - tool.back()).norm(), 2 * r);  // the gap is narrower than the neck
  // The loop (closed by its gap) winds once around the cylinder's axis.
  double winding = 0;
  for (std::size_t k = 0; k < tool.size(); ++k) {
    const Vec3 a = tool[k] - centre, b = tool[(k + 1) % tool.size()] - centre;
    winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
  }
  EXPECT_NEAR(std::abs(winding), 2 * M_PI, 1e-9);
}

TEST(SimWorld, MotionsAreDeterministic) {
  auto run = [] {
    cagebench::GripperWorld world(cylinder_mesh(Vec3(0.3, 0.02, 0.01), 0.015, 0.1, 48), pr2());
    const Vec3 v1 = Vec3(1, 0.2, -0.1).normalized();
    const auto start = cagebench::collision_free_eef_position(world, v1, Vec3(0, 0.3, 1),
                                                              Vec3(0.3, 0.02, 0.01), 0.01);
    EXPECT_TRUE(start.has_value());
    const cagebench::MotionResult moved = cagebench::move_until_collision(world, *start, v1, 0.5);
    return cagebench::close_until_collision(world, moved.pose);
  };
  const cagebench::MotionResult a = run(), b = run();
  EXPECT_EQ(a.pose.phi, b.pose.phi);
  EXPECT_EQ(a.travelled, b.travelled);
  EXPECT_TRUE((a.pose.palm.matrix().array() == b.pose.palm.matrix().array()).all());
}

}  // namespace
