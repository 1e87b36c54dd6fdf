#pragma once
// A solid box in any orientation (a gripper link, a caging tool, a drawn box), and the overlap
// test between two of them.

#include "cagebench/geometry/types.hpp"

#include <cmath>
#include <vector>

namespace cagebench {

// A world-space oriented box: world point = center + rotation * local, local in
// [-half_extents, half_extents]; the columns of rotation are the box's axes. Metres.
struct OrientedBox {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 half_extents = Vec3::Zero();
};

// True when the two boxes overlap by more than `tolerance` along every separating axis (the 15
// axes of the separating axis theorem; touching boxes do not overlap).
inline bool boxes_overlap(const OrientedBox& p, const OrientedBox& q, double tolerance = 1e-9) {
  const Vec3 d = q.center - p.center;
  std::vector<Vec3> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(p.rotation.col(i));
    axes.push_back(q.rotation.col(i));
  }
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec3 c = p.rotation.col(i).cross(q.rotation.col(k));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  for (const Vec3& axis : axes) {
    double rp = 0, rq = 0;
    for (int i = 0; i < 3; ++i) {
      rp += p.half_extents[i] * std::abs(axis.dot(p.rotation.col(i)));
      rq += q.half_extents[i] * std::abs(axis.dot(q.rotation.col(i)));
    }
    if (std::abs(axis.dot(d)) >= rp + rq - tolerance) return false;
  }
  return true;
}

}  // namespace cagebench
